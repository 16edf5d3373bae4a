// The profiles of a radiography experiment (analyse_experiment) on a sequence whose motion is
// known: a pack of grains that the push plate lifts as a rigid body, so no grain moves
// relative to another and the pack's volume does not change.
#include "rigid_lift_scene.hpp"

#include <catch2/catch.hpp>
#include <cmath>

using namespace mush::analysis;

TEST_CASE("eps_vol is profiled from the plate's last position, not from the rows it swept") {
    // 120 x 200 px of 10 um, grains of 130 um (13 px), the plate's face 10 px above the bottom
    // edge, lifted 5 px per frame for 5 frames: 25 px (1.9 d) of travel. The rows it sweeps
    // hold the pack at frame 0 and nothing at the last: profiled from the plate's frame-0
    // place, the first bins read g_S0 / g_S of an empty region (4.5 here, 37 in a 5 d
    // grain-liquid member).
    // The pack up to 33 rows below the top edge at frame 0 (25 px below the window-only rows:
    // they stay free of grains in every frame).
    const test::RigidLiftScene sc(8, 33);
    const ExperimentDeclaration& d = sc.d;
    const int H = sc.geo.height, frames = sc.frames;
    const ImageStack raw = sc.raw();
    const ExperimentAnalysis a = analyse_experiment(raw, sc.dark(), sc.open(), d, 8);
    // eps_vol of the last frame in the rows the plate has swept (at the plate's width): the
    // pack was there at frame 0, nothing is there now.
    const double plate_row0 = H - 0.5 - d.plate_y_m / d.pixel_size_m;
    const double travel_px =
        (frames - 1) * d.plate_speed_m_per_s * d.frame_interval_s / d.pixel_size_m;
    double swept = 0;
    int n_swept = 0;
    const Image& e = a.eps_vol.back();
    for (int j = int(plate_row0 - travel_px) + 1; j < int(plate_row0); ++j)
        for (int i = 30; i < 90; ++i)
            if (std::isfinite(e.at(i, j))) {
                swept += e.at(i, j);
                ++n_swept;
            }
    swept /= std::max(1, n_swept);
    INFO("eps_vol in the swept rows " << swept << " over " << n_swept << " px");
    REQUIRE(swept > 2); // measured 4.5
    std::vector<double> eps, Y;
    for (size_t i = 0; i < a.profiles.size(); ++i)
        if (a.profiles.group[i] == "eps_vol") {
            eps.push_back(a.profiles.value[i]);
            Y.push_back(a.profiles.coordinate_m[i]);
            CHECK(a.profiles.quantity[i] == "volumetric strain");
        }
    REQUIRE(eps.size() == 8);
    // From 1 d above the plate's last face: the first bin's lower edge.
    const double bin = Y[1] - Y[0];
    CHECK(Y.front() - 0.5 * bin == Approx(d.mean_grain_size_m).epsilon(1e-9));
    for (size_t b = 0; b < eps.size(); ++b) {
        INFO("bin " << b << " at Y = " << Y[b] << " m: eps_vol " << eps[b]);
        // Not the swept region's reading. (Not 0 either: on this rigid lift XIP reads 0.4-1.3
        // in the pack, its g_S,REV^n of the shifted frame about half of frame 0's: a bias of
        // XIP's frame-n thickness on a pack with no volume change, docs/imaging.md.)
        CHECK(std::abs(eps[b]) < 0.5 * swept);
    }
    // The lift itself: DIC reads the whole pack moving with the plate.
    for (size_t i = 0; i < a.profiles.size(); ++i)
        if (a.profiles.group[i] == "uy_far" && std::isfinite(a.profiles.value[i]))
            CHECK(a.profiles.value[i] == Approx(1.0).margin(0.05));
}

// The profiles of a radiography experiment (analyse_experiment) on a sequence whose motion is
// known: a pack of grains that the push plate lifts as a rigid body, so no grain moves
// relative to another and the pack's volume does not change.
#include "experiment/radiograph_experiment.hpp"
#include "synth/detector.hpp"
#include "synth/radiograph.hpp"

#include <catch2/catch.hpp>
#include <cmath>
#include <random>

using namespace mush::analysis;

TEST_CASE("eps_vol is profiled from the plate's last position, not from the rows it swept") {
    // 120 x 200 px of 10 um, grains of 130 um (13 px), the plate's face 10 px above the bottom
    // edge, lifted 5 px per frame for 5 frames: 25 px (1.9 d) of travel. The rows it sweeps
    // hold the pack at frame 0 and nothing at the last: profiled from the plate's frame-0
    // place, the first bins read g_S0 / g_S of an empty region (4.5 here, 37 in a 5 d
    // grain-liquid member).
    ExperimentDeclaration d;
    d.pixel_size_m = 10e-6;
    d.window_only_rows = 8;
    d.frame_interval_s = 1;
    d.plate_speed_m_per_s = 5 * d.pixel_size_m;
    d.mean_grain_size_m = 130e-6;
    d.plate_x_min_m = 0.3e-3;
    d.plate_x_max_m = 0.9e-3;
    d.plate_y_m = 10 * d.pixel_size_m;
    const int W = 120, H = 200, frames = 6;
    ImagingGeometry geo;
    geo.width = W;
    geo.height = H;
    geo.pixel_size_m = d.pixel_size_m;
    geo.supersample = 2;
    SampleModel s;
    s.window_only_rows = d.window_only_rows;
    // Overlapping disks of radius 6.5 px at a solid fraction of about 0.6, from the plate's
    // face to 33 rows below the top edge at frame 0 (25 px below the window-only rows: they
    // stay free of grains in every frame).
    const double r = 0.5 * d.mean_grain_size_m;
    const double y_lo = d.plate_y_m + r, y_hi = (H - 33) * d.pixel_size_m - r;
    std::mt19937 rng(5);
    std::uniform_real_distribution<double> ux(-r, W * d.pixel_size_m + r), uy(y_lo, y_hi);
    GrainState pack;
    const int n = int(0.92 * (W * d.pixel_size_m + 2 * r) * (y_hi - y_lo) / (M_PI * r * r));
    for (int i = 0; i < n; ++i) {
        pack.x.push_back(ux(rng));
        pack.y.push_back(uy(rng));
        pack.r.push_back(r);
    }
    DetectorModel det; // as mush synth-experiment renders
    det.blur_sigma_px = 1;
    det.poisson = true;
    det.read_noise_counts = 5;
    det.dark_counts = 200;
    det.flat_amplitude = 0.03;
    ImageStack raw;
    for (int k = 0; k < frames; ++k) {
        GrainState g = pack;
        for (double& y : g.y)
            y += k * d.plate_speed_m_per_s * d.frame_interval_s;
        raw.push(expose(transmitted_intensity(solid_path_length(g, geo, s), s), det, k));
    }
    const ExperimentAnalysis a = analyse_experiment(raw, dark_image(W, H, det, 0),
                                                    open_beam_image(W, H, s.incident_counts, det, 0),
                                                    d, 8);
    // eps_vol of the last frame in the rows the plate has swept (at the plate's width): the
    // pack was there at frame 0, nothing is there now.
    const double plate_row0 = H - 0.5 - d.plate_y_m / d.pixel_size_m;
    const double travel_px = (frames - 1) * d.plate_speed_m_per_s * d.frame_interval_s /
                             d.pixel_size_m;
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

// Registration on fiducial markers: a drifting stage moves the sample and its markers together
// in the field of view; the pipeline measures the drift from the markers and takes it out, so
// the profiles read what the grains did relative to the cell.
#include "common/error.hpp"
#include "experiment/drift_registration.hpp"
#include "normalize/normalize.hpp"
#include "rigid_lift_scene.hpp"

#include <catch2/catch.hpp>
#include <cmath>

using namespace mush::analysis;

namespace {

// The rigid lift with 24 window-only rows, the pack 54 rows below the top edge (lifted 25 px
// and drifted it stays clear of them), and two markers of radius 4 px at row 9.5.
struct Scene : test::RigidLiftScene {
    Scene() : RigidLiftScene(24, 54) {
        d.fiducials.radius_m = 4 * d.pixel_size_m;
        for (double x_px : {20.0, 100.0}) {
            d.fiducials.x_m.push_back((x_px + 0.5) * d.pixel_size_m);
            d.fiducials.y_m.push_back((geo.height - 0.5 - 9.5) * d.pixel_size_m);
        }
    }
};

double profile_mean(const ExperimentAnalysis& a, const std::string& group) {
    double sum = 0;
    int n = 0;
    for (size_t i = 0; i < a.profiles.size(); ++i)
        if (a.profiles.group[i] == group && std::isfinite(a.profiles.value[i])) {
            sum += a.profiles.value[i];
            ++n;
        }
    return n ? sum / n : NAN;
}

} // namespace

TEST_CASE("the markers' centroids give the stage's drift to a few hundredths of a pixel") {
    const Scene sc;
    const double dx = 0.53 * sc.d.pixel_size_m, dy = -0.31 * sc.d.pixel_size_m; // per frame
    const ImageStack raw = sc.raw(dx, dy);
    NormalizationSettings ns;
    ns.dose_region = Region{0, 0, sc.geo.width, sc.d.window_only_rows};
    ImageStack T;
    for (const Image& im : raw.frames)
        T.push(normalize_intensity(im, sc.dark(), sc.open(), ns));
    std::vector<double> x, y;
    for (size_t i = 0; i < sc.d.fiducials.x_m.size(); ++i) {
        x.push_back(sc.d.fiducials.x_m[i] / sc.d.pixel_size_m - 0.5);
        y.push_back(sc.geo.height - 0.5 - sc.d.fiducials.y_m[i] / sc.d.pixel_size_m);
    }
    const MarkerDrift md = track_markers(T, x, y, 4.0);
    REQUIRE(md.dx_px.size() == size_t(sc.frames));
    for (int k = 0; k < sc.frames; ++k) {
        INFO("frame " << k << ": " << md.dx_px[k] << ", " << md.dy_px[k] << " px, spread "
                      << md.spread_px[k]);
        CHECK(md.dx_px[k] == Approx(0.53 * k).margin(0.03));
        CHECK(md.dy_px[k] == Approx(0.31 * k).margin(0.03)); // y up is rows down: -dy
        CHECK(md.spread_px[k] < 0.05);
    }
}

TEST_CASE("a marker drifting towards the sample is tracked in its cut window, then refused") {
    const Scene sc;
    std::vector<double> x, y;
    for (size_t i = 0; i < sc.d.fiducials.x_m.size(); ++i) {
        x.push_back(sc.d.fiducials.x_m[i] / sc.d.pixel_size_m - 0.5);
        y.push_back(sc.geo.height - 0.5 - sc.d.fiducials.y_m[i] / sc.d.pixel_size_m);
    }
    auto normalised = [&](const ImageStack& raw) {
        NormalizationSettings ns;
        ns.dose_region = Region{0, 0, sc.geo.width, sc.d.window_only_rows};
        ImageStack T;
        for (const Image& im : raw.frames)
            T.push(normalize_intensity(im, sc.dark(), sc.open(), ns));
        return T;
    };
    // 0.8 px down per frame: from row 9.5 to 13.5, the later frames' windows cut at row 20
    // (3 rows short of the pack's; the marker's edge, 6 px below its centre, stays above).
    const MarkerDrift md =
        track_markers(normalised(sc.raw(0, -0.8 * sc.d.pixel_size_m)), x, y, 4.0, 24);
    for (int k = 0; k < sc.frames; ++k) {
        INFO("frame " << k << ": " << md.dx_px[k] << ", " << md.dy_px[k] << " px");
        CHECK(md.dy_px[k] == Approx(0.8 * k).margin(0.03));
        CHECK(std::abs(md.dx_px[k]) < 0.03);
    }
    // 1.6 px per frame: at frame 3 (row 14.3) the marker's edge comes within the blur of the
    // pack's rows (frame 2, at row 12.7, is still clear).
    CHECK_THROWS_WITH(track_markers(normalised(sc.raw(0, -1.6 * sc.d.pixel_size_m)), x, y, 4.0, 24),
                      Catch::Contains("the drift takes it within") && Catch::Contains("frame 3"));
}

TEST_CASE("a drifting stage biases the profiles; registered on the markers they read the lift") {
    const Scene sc;
    const double dx = 0.6 * sc.d.pixel_size_m, dy = 0.3 * sc.d.pixel_size_m;
    const ImageStack raw = sc.raw(dx, dy);
    // Registered: the pack rose with the plate (uy 1) and did not move sideways (ux 0).
    const ExperimentAnalysis a = analyse_experiment(raw, sc.dark(), sc.open(), sc.d, 8);
    REQUIRE(a.drift_x_m.size() == size_t(sc.frames));
    CHECK(a.drift_x_m.back() == Approx(5 * dx).epsilon(0.03));
    CHECK(a.drift_y_m.back() == Approx(5 * dy).epsilon(0.05));
    // uy_near: the band next to the plate, inside the pack in every frame (the far band holds
    // the pack's top edge here, which DIC follows less well: 0.91 with no drift at all).
    INFO("registered: uy_near " << profile_mean(a, "uy_near") << ", ux_mid "
                                << profile_mean(a, "ux_mid"));
    CHECK(profile_mean(a, "uy_near") == Approx(1.0).margin(0.01));
    CHECK(std::abs(profile_mean(a, "ux_mid")) < 0.01);
    // The same radiographs without the markers declared: the drift is read as grain motion,
    // 3 px of x over 25 px of lift (0.12) and 1.5 px of y (0.06).
    ExperimentDeclaration blind = sc.d;
    blind.fiducials = {};
    const ExperimentAnalysis b = analyse_experiment(raw, sc.dark(), sc.open(), blind, 8);
    INFO("not registered: uy_near " << profile_mean(b, "uy_near") << ", ux_mid "
                                    << profile_mean(b, "ux_mid"));
    CHECK(b.drift_x_m.empty());
    CHECK(profile_mean(b, "ux_mid") == Approx(0.12).margin(0.01));
    CHECK(profile_mean(b, "uy_near") == Approx(1.06).margin(0.01));
}

TEST_CASE("a marker outside the window-only rows or where none absorbs is refused by name") {
    const Scene sc;
    const ImageStack raw = sc.raw();
    ExperimentDeclaration low = sc.d;
    low.fiducials.y_m[1] = 100 * sc.d.pixel_size_m; // in the pack
    CHECK_THROWS_WITH(analyse_experiment(raw, sc.dark(), sc.open(), low, 8),
                      Catch::Contains("entry 2 of fiducials.x") &&
                          Catch::Contains("window-only rows"));
    ExperimentDeclaration wrong = sc.d;
    wrong.fiducials.x_m[0] = 60.5 * sc.d.pixel_size_m; // nothing there
    CHECK_THROWS_AS(analyse_experiment(raw, sc.dark(), sc.open(), wrong, 8), mush::InputError);
    CHECK_THROWS_WITH(analyse_experiment(raw, sc.dark(), sc.open(), wrong, 8),
                      Catch::Contains("is not found in frame 0"));
}

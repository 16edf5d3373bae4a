#include "common/error.hpp"
#include "common/h5io.hpp"
#include "dic/correlate.hpp"
#include "dic/strain.hpp"
#include "normalize/normalize.hpp"
#include "profiles/displacement_profile.hpp"
#include "profiles/roi_profile.hpp"
#include "synth/detector.hpp"
#include "synth/radiograph.hpp"
#include "synth/rasterize.hpp"
#include "synth/speckle.hpp"
#include "xip/scattered_interpolation.hpp"
#include "xip/xip.hpp"

#include <catch2/catch.hpp>
#include <cmath>
#include <filesystem>
#include <unistd.h>

namespace fs = std::filesystem;
using namespace mush::analysis;

namespace {
ImagingGeometry small_geo() {
    ImagingGeometry g;
    g.width = 200;
    g.height = 160;
    g.pixel_size_m = 2.5e-6;
    return g;
}
GrainState one_disk(double x, double y, double r) {
    GrainState g;
    g.x = {x};
    g.y = {y};
    g.r = {r};
    return g;
}
} // namespace

TEST_CASE("anti-aliased coverage integrates to the disk area") {
    const auto geo = small_geo();
    const double r = 31.3 * geo.pixel_size_m;
    const Image c = grain_coverage(one_disk(101.7 * 2.5e-6, 77.2 * 2.5e-6, r), geo);
    double sum = 0;
    for (float v : c.pixels)
        sum += v;
    CHECK(sum == Approx(M_PI * 31.3 * 31.3).epsilon(2e-3));
}

TEST_CASE("Eq. 1: column and sphere grains attenuate as Beer-Lambert says") {
    auto geo = small_geo();
    SampleModel s;
    const double r = 40 * geo.pixel_size_m; // 100 um: sphere diameter 200 um > 180 um slab
    const GrainState g = one_disk(geo.x_m(100), geo.y_m(80), r);
    const Image lc = solid_path_length(g, geo, s);
    CHECK(lc.at(100, 80) == Approx(s.thickness_m));
    CHECK(lc.at(5, 5) == 0.0f);
    const Image I = transmitted_intensity(lc, s);
    const double cell = std::exp(-s.mu_cell_per_m * s.cell_thickness_m);
    CHECK(I.at(100, 80) == Approx(s.incident_counts * cell * std::exp(-s.mu_solid_per_m * s.thickness_m)).epsilon(1e-5));
    CHECK(I.at(5, 5) == Approx(s.incident_counts * cell * std::exp(-s.mu_liquid_per_m * s.thickness_m)).epsilon(1e-5));
    s.shape = GrainShape::Sphere;
    const Image ls = solid_path_length(g, geo, s);
    CHECK(ls.at(100, 80) == Approx(s.thickness_m)); // chord 200 um clipped to the slab
    // 30 px off centre: chord 2 sqrt(40^2 - 30^2) px = 132 um < slab
    CHECK(ls.at(130, 80) == Approx(2 * std::sqrt(1600.0 - 900.0) * 2.5e-6).epsilon(5e-3));
    CHECK_THROWS_AS(parse_grain_shape("cube"), mush::InputError);
}

TEST_CASE("dark/open-beam/dose normalisation recovers the transmission") {
    const int w = 64, h = 48;
    Image ideal(w, h, 12000.f);
    for (int i = 0; i < w; ++i)
        ideal.at(i, 30) = 6000.f;
    DetectorModel d;
    d.dark_counts = 150;
    d.flat_amplitude = 0.1;
    d.dose_drift_per_frame = -0.01;
    d.poisson = true;
    Image raw = expose(ideal, d, 3);
    raw.at(10, 10) = 60000.f; // a hot pixel
    const Image dark = dark_image(w, h, d, 0);
    const Image open = open_beam_image(w, h, 20000, d, 0);
    NormalizationSettings ns;
    ns.dose_region = {0, 0, w, 8};
    ns.dose_reference = 0.6; // transmission of the reference region in frame 0
    ns.outlier_threshold = 8;
    NormalizationReport rep;
    const Image t = normalize_intensity(raw, dark, open, ns, &rep);
    CHECK(rep.outliers >= 1);
    CHECK(rep.dose_factor == Approx(std::pow(0.99, 3)).epsilon(2e-3));
    CHECK(region_mean(t, Region{0, 10, w, 15}) == Approx(0.6).epsilon(2e-3));
    CHECK(t.at(10, 10) == Approx(0.6).epsilon(0.05)); // the hot pixel is gone
    Region outside{60, 40, 10, 10};
    CHECK_THROWS_WITH(region_mean(t, outside), Catch::Contains("not inside"));
    // A hot pixel of the dark current is in all three images: cleaned in the raw and the open
    // beam only, it gave (r - h) / (o - h) there (NaN where h > o).
    // A dark frame with read noise, as a camera's (a constant one has no scatter to measure
    // an outlier against).
    DetectorModel dn = d;
    dn.read_noise_counts = 5;
    Image dark_hot = dark_image(w, h, dn, 0), raw_hot = raw, open_hot = open;
    dark_hot.at(20, 20) += 30000.f;
    raw_hot.at(20, 20) += 30000.f;
    open_hot.at(20, 20) += 30000.f;
    const Image th = normalize_intensity(raw_hot, dark_hot, open_hot, ns, nullptr);
    CHECK(th.at(20, 20) == Approx(0.6).epsilon(0.05));
}

TEST_CASE("XIP's pixel noise of a ratio image is the noise's standard deviation") {
    // Its residual to the 3x3 median is narrower than the noise (the pixel is one of its own
    // median's nine): 1.4826 MAD of it is 0.869 sigma. Divided by 1.13 as if wider, it read
    // 0.77 sigma until session 29.
    const int w = 300, h = 300;
    Image r(w, h, 0.5f);
    uint64_t state = 12345;
    const auto uniform = [&] { // splitmix64 in (0, 1)
        state += 0x9E3779B97F4A7C15ull;
        uint64_t z = state;
        z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
        z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
        return (double((z ^ (z >> 31)) >> 11) + 0.5) / 9007199254740992.0;
    };
    const double sigma = 0.03;
    for (float& v : r.pixels) // Box-Muller
        v += float(sigma * std::sqrt(-2 * std::log(uniform())) * std::cos(2 * M_PI * uniform()));
    CHECK(ratio_noise(r, 0) == Approx(sigma).epsilon(0.03));
}

TEST_CASE("DEM snapshots round-trip and a wrong schema is named") {
    fs::path d = fs::temp_directory_path() / ("mush-snap-" + std::to_string(getpid()));
    fs::create_directories(d);
    GrainState g = random_disks(1e-3, 1e-3, 50e-6, 0.2, 0.4, 3);
    REQUIRE(g.size() > 20);
    for (size_t i = 0; i < g.size(); ++i)
        for (size_t j = i + 1; j < g.size(); ++j)
            REQUIRE(std::hypot(g.x[i] - g.x[j], g.y[i] - g.y[j]) >= g.r[i] + g.r[j]);
    g.time_s = 4.5;
    write_grain_snapshot(d / "s.h5", g);
    const GrainState b = read_dem_snapshot(d / "s.h5");
    CHECK(b.x == g.x);
    CHECK(b.r == g.r);
    CHECK(b.time_s == 4.5);
    {
        auto f = mush::h5::create_file(d / "bad.h5");
        auto c = mush::h5::open_or_create_group(f, "circles");
        mush::h5::write(c, "position", std::vector<double>{0, 0, 1, 1}, {2, 2}, "m");
    }
    CHECK_THROWS_WITH(read_dem_snapshot(d / "bad.h5"), Catch::Contains("/circles/radius"));
}

TEST_CASE("speckle grey levels are fixed per grain") {
    SpeckleSettings s;
    const auto a = grain_grey_levels(10, s), b = grain_grey_levels(20, s);
    for (size_t k = 0; k < 10; ++k) {
        CHECK(a[k] == b[k]);
        CHECK(a[k] >= s.grey_min);
        CHECK(a[k] <= s.grey_max);
    }
}

TEST_CASE("thin-plate interpolation reproduces a plane") {
    std::vector<ScatteredPoint> pts;
    for (int k = 0; k < 30; ++k) {
        const double x = (k * 37) % 200, y = (k * 53) % 150;
        pts.push_back({x, y, 180e-6 + 1e-8 * x - 2e-8 * y});
    }
    const Image f = interpolate_scattered(pts, 200, 150, 0, 1e-9);
    CHECK(f.at(120, 40) == Approx(180e-6 + 1e-8 * 120 - 2e-8 * 40).epsilon(1e-4));
    CHECK(interpolate_scattered({}, 10, 10, 7.0).at(3, 3) == 7.0f);
}

TEST_CASE("Eq. 11 profile and e_norm") {
    DicField f;
    f.x0 = 0;
    f.y0 = 0;
    f.step = 10;
    f.step_y = 10;
    f.resize(101, 201);
    for (int j = 0; j < f.ny; ++j)
        for (int i = 0; i < f.nx; ++i) {
            const size_t k = f.index(i, j);
            f.u[k] = 0;
            f.v[k] = -(2000 - f.y(j)) * 0.01; // decays away from the plate at row 2000 (px)
        }
    ProfileLine l;
    l.x_px = 500;
    l.y_plate_px = 2000;
    const auto p = displacement_profile(f, l, 40 * 2.5e-6);
    REQUIRE(p.Y_m.size() == 2751);
    // at Y = 250 um = 100 px: |v| = 1 px = 2.5 um -> relative 2.5/100
    CHECK(p.relative()[0] == Approx(0.025).epsilon(1e-6));
    CHECK(e_norm(p, p) == Approx(0.0));
    auto q = p;
    for (auto& v : q.delta_m)
        v *= 1.1;
    double mean_rel = 0;
    for (double r : p.relative())
        mean_rel += r / p.Y_m.size();
    CHECK(e_norm(p, q) == Approx(10.0 * mean_rel).epsilon(1e-6));

    Image im(50, 40, 1.0f);
    for (int j = 0; j < 40; ++j)
        im.at(10, j) = 3.0f;
    const auto r = roi_profile(im, Region{5, 5, 20, 30}, AverageAlong::Y);
    CHECK(r.mean[5] == 3.0);
    CHECK(r.mean[0] == 1.0);
    compute_strains(f, 1);
    const auto dv = roi_profile(f, dic_divergence(f), Region{0, 0, 1000, 2000}, AverageAlong::X);
    CHECK(dv.coordinate_px.size() > 100);
    CHECK(dv.mean[10] == Approx(0.01).epsilon(1e-6)); // dv/dy = +0.01
}

#include "xip/xip.hpp"

TEST_CASE("XIP thickness criteria (a), (b), (c) recover a thicker sample") {
    ImagingGeometry geo;
    geo.width = geo.height = 400;
    const double d = 30, r = d / 2 * geo.pixel_size_m, W = geo.width * geo.pixel_size_m;
    GrainState g = random_disks(W, W, r, 0.2, 0.45, 5);
    SampleModel sm;
    const Image I0 = transmitted_intensity(solid_path_length(g, geo, sm), sm);
    Image thick(geo.width, geo.height, static_cast<float>(sm.thickness_m * 1.05));
    const Image In = transmitted_intensity(solid_path_length(g, geo, sm, &thick), sm, &thick);
    XipSettings xs;
    xs.grain_size_px = d;
    const XipReference ref = xip_reference(I0, xs);
    // With r_S = 1 the rolling-ball maximum falls ~1% short of the grain level inside liquid
    // pockets wider than the ball (45% solid here), so Eq. 4a reads ~3% thin (docs/imaging.md).
    CHECK(ref.L_alloy == Approx(sm.thickness_m).epsilon(0.05));
    auto check_frame = [&](const Image* disp, double plate, ThicknessCriterion want,
                           double liquid_tolerance) {
        XipSettings s2 = xs;
        s2.liquid_tolerance = liquid_tolerance;
        const XipFrame f = xip_frame(ref, In, s2, disp, plate);
        REQUIRE(!f.points.empty());
        size_t n_want = 0;
        for (const auto& p : f.points)
            n_want += p.criterion == want;
        CHECK(n_want == f.points.size());
        // Eq. 5 / 6 give L^n relative to the measured L^0: compare the ratio.
        CHECK(f.thickness.at(200, 200) / ref.L_alloy == Approx(1.05).epsilon(0.01));
        double g_mean = 0;
        size_t n = 0;
        for (size_t k = 0; k < f.g_rev.size(); ++k)
            if (std::isfinite(f.eps_vol.pixels[k])) {
                g_mean += f.eps_vol.pixels[k];
                ++n;
            }
        // Grains did not move: no volumetric strain, up to the L_alloy^0 bias above.
        CHECK(std::fabs(g_mean / n) < 0.035);
    };
    // (b): no displacement information, liquid pockets everywhere at 45% solid
    check_frame(nullptr, 0, ThicknessCriterion::LiquidInterstice, xs.liquid_tolerance);
    // (a): grains moved less than 5% of the plate displacement
    Image still(geo.width, geo.height, 0.1f);
    check_frame(&still, 1e-3, ThicknessCriterion::SmallDisplacement, xs.liquid_tolerance);
    // (c): grains moved with the plate (> 95%), plate beyond 0.25 mm -> Eq. 6 on I_S,max
    Image moved(geo.width, geo.height, static_cast<float>(0.3e-3 / geo.pixel_size_m));
    // (no pixel counted as liquid, as in a compacted zone, so (b) cannot apply)
    check_frame(&moved, 0.3e-3, ThicknessCriterion::Compacted, -1.0);
}

#include "profiles/grain_strain.hpp"

TEST_CASE("triangle strains of grain centres recover a homogeneous deformation") {
    const GrainState g = random_disks(2e-3, 2e-3, 60e-6, 0.2, 0.45, 21);
    const auto tris = delaunay(g.x, g.y);
    // Euler: a triangulation of n points with h hull points has 2n - 2 - h triangles.
    CHECK(tris.size() > g.size());
    CHECK(tris.size() < 2 * g.size());
    // stretch 2% in x, -1% in y, then rotate by 0.2 rad: strain must not see the rotation
    const double c = std::cos(0.2), s = std::sin(0.2);
    GrainState d = g;
    for (size_t k = 0; k < g.size(); ++k) {
        const double X = 1.02 * g.x[k], Y = 0.99 * g.y[k];
        d.x[k] = c * X - s * Y;
        d.y[k] = s * X + c * Y;
    }
    const auto st = grain_triangle_strains(g, d, 3.0); // a loose (45%) random packing
    REQUIRE(st.size() > g.size() / 2);
    double worst = 0;
    for (const auto& t : st) {
        worst = std::max(worst, std::fabs(t.exx - 0.02));
        worst = std::max(worst, std::fabs(t.eyy + 0.01));
        worst = std::max(worst, std::fabs(t.exy));
        worst = std::max(worst, std::fabs(t.area_strain - (1.02 * 0.99 - 1)));
    }
    CHECK(worst < 1e-9);
    GrainState fewer = g;
    fewer.r.pop_back();
    fewer.x.pop_back();
    fewer.y.pop_back();
    CHECK_THROWS_AS(grain_triangle_strains(g, fewer), mush::InputError);
}

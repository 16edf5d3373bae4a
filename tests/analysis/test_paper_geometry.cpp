// Paper analysis, geometry and statistics: membrane-polygon areas and eps_vol (Eq. 12), the
// polygon mask and mean liquid pressure change of a lattice (Eq. 13), and the least-squares fits
// of M and of the critical state line; the shares of the plate's push in the force balance.
#include "exchange/node_kind.hpp"
#include "paper/assembly_area.hpp"
#include "paper/critical_state_fit.hpp"
#include "paper/force_balance.hpp"
#include "paper/liquid_field.hpp"

#include <catch2/catch.hpp>
#include <cmath>
#include <numbers>

using namespace mush::analysis::paper;

namespace {
std::vector<Point2> regular_polygon(int n, double radius, double cx, double cy) {
    std::vector<Point2> p;
    for (int k = 0; k < n; ++k) {
        const double a = 2 * std::numbers::pi * k / n;
        p.push_back({cx + radius * std::cos(a), cy + radius * std::sin(a)});
    }
    return p;
}
} // namespace

TEST_CASE("shoelace area of a square and of a regular polygon, both orientations") {
    std::vector<Point2> sq{{0, 0}, {2e-3, 0}, {2e-3, 1e-3}, {0, 1e-3}};
    CHECK(signed_polygon_area(sq) == Approx(2e-6).epsilon(1e-12));
    std::vector<Point2> cw(sq.rbegin(), sq.rend());
    CHECK(signed_polygon_area(cw) == Approx(-2e-6).epsilon(1e-12));
    const int n = 64;
    const double R = 1e-3;
    const double exact = 0.5 * n * R * R * std::sin(2 * std::numbers::pi / n);
    CHECK(signed_polygon_area(regular_polygon(n, R, 0.3, 0.1)) == Approx(exact).epsilon(1e-10));
}

TEST_CASE("polygon area inside a rectangle: convex and concave subjects") {
    std::vector<Point2> sq{{0, 0}, {4, 0}, {4, 4}, {0, 4}};
    CHECK(polygon_area_inside_rectangle(sq, 1, 3, -1, 1) == Approx(2.0)); // 2 x 1 strip
    CHECK(polygon_area_inside_rectangle(sq, 5, 6, 0, 1) == 0);
    CHECK(polygon_area_inside_rectangle(sq, 1, 3, 0, 0) == 0); // empty rectangle (u_y = 0)
    // A U-shape (concave): the notch [1.5, 2.5] x [1, 4] is not part of it.
    std::vector<Point2> u{{0, 0}, {4, 0}, {4, 4}, {2.5, 4}, {2.5, 1}, {1.5, 1}, {1.5, 4}, {0, 4}};
    CHECK(std::abs(signed_polygon_area(u)) == Approx(16 - 3));
    // Rectangle [1, 3] x [0.5, 3]: 2 x 2.5 = 5 minus the notch part [1.5, 2.5] x [1, 3] = 2.
    CHECK(polygon_area_inside_rectangle(u, 1, 3, 0.5, 3) == Approx(3.0).epsilon(1e-12));
}

TEST_CASE("eps_vol of a membrane scaled about its centre is 2 ln s; the plate's bite is removed") {
    const auto m0 = regular_polygon(80, 2e-3, 5e-3, 5e-3);
    auto m1 = m0;
    const double s = 0.97;
    for (auto& p : m1)
        p = {5e-3 + s * (p.x - 5e-3), 5e-3 + s * (p.y - 5e-3)};
    PlateFootprint none{4e-3, 6e-3, 0, 0};
    const auto a0 = assembly_area(m0, none);
    const auto a1 = assembly_area(m1, none);
    CHECK(a0.penetration == 0);
    CHECK(volumetric_strain(a1.area(), a0.area()) == Approx(2 * std::log(s)).epsilon(1e-12));
    // A square membrane cut by a plate of width 1 mm that has moved 0.4 mm above its bottom edge:
    // the polygon did not wrap over the plate, so 1 x 0.4 mm^2 is removed.
    std::vector<Point2> sq{{0, 0}, {4e-3, 0}, {4e-3, 4e-3}, {0, 4e-3}};
    const auto a = assembly_area(sq, {1.5e-3, 2.5e-3, -0.1e-3, 0.4e-3});
    CHECK(a.penetration == Approx(0.4e-6).epsilon(1e-12));
    CHECK(a.area() == Approx(16e-6 - 0.4e-6).epsilon(1e-12));
    CHECK(volumetric_strain(a.area(), 16e-6) == Approx(std::log(15.6 / 16)).epsilon(1e-12));
    CHECK_THROWS(volumetric_strain(0, 1));
}

TEST_CASE("a measurement circle inside or sticking out of the membrane polygon") {
    std::vector<Point2> sq{{0, 0}, {4, 0}, {4, 4}, {0, 4}};
    CHECK(disk_inside_polygon(sq, 2, 2, 1.99));
    CHECK_FALSE(disk_inside_polygon(sq, 2, 2, 2.01));
    CHECK_FALSE(disk_inside_polygon(sq, 5, 2, 0.1)); // centre outside
    CHECK(disk_inside_polygon(sq, 3, 1, 0.99));
}

TEST_CASE("the part of a measurement circle inside the polygon: exact areas") {
    const double pi = std::numbers::pi;
    std::vector<Point2> sq{{0, 0}, {4, 0}, {4, 4}, {0, 4}};
    std::vector<Point2> cw(sq.rbegin(), sq.rend()); // either orientation
    CHECK(disk_polygon_area(sq, 2, 2, 1) == Approx(pi).epsilon(1e-12));
    CHECK(disk_polygon_area(cw, 2, 2, 1) == Approx(pi).epsilon(1e-12));
    CHECK(disk_polygon_area(sq, 4, 2, 1) == Approx(pi / 2).epsilon(1e-12)); // on an edge
    CHECK(disk_polygon_area(sq, 4, 4, 1) == Approx(pi / 4).epsilon(1e-12)); // on a corner
    CHECK(disk_polygon_area(sq, 2, 2, 3) == Approx(16).epsilon(1e-12));     // holds it
    CHECK(disk_polygon_area(sq, 9, 9, 1) == 0);                             // apart
    // A segment: the disk's centre 0.5 from the edge x = 4, outside.
    const double seg = std::acos(0.5) - 0.5 * std::sqrt(0.75);
    CHECK(disk_polygon_area(sq, 4.5, 2, 1) == Approx(seg).epsilon(1e-12));
    // A concave corner (an L): three quarters of the disk at the inner corner (2, 2).
    std::vector<Point2> ell{{0, 0}, {4, 0}, {4, 2}, {2, 2}, {2, 4}, {0, 4}};
    CHECK(disk_polygon_area(ell, 2, 2, 1) == Approx(0.75 * pi).epsilon(1e-12));
}

TEST_CASE("grain material beyond the polygon inside a measurement circle, on a raster") {
    // Grains centred on the edge x = 4 of the square: half of each lies outside.
    std::vector<Point2> sq{{0, 0}, {4, 0}, {4, 4}, {0, 4}};
    std::vector<Disk> g{{4, 1.5, 0.2}, {4, 2.0, 0.2}, {4, 2.5, 0.2}, {3, 2, 0.2}, {6, 2, 0.3}};
    const double half = 0.5 * std::numbers::pi * 0.04;
    // The circle about (4, 2) of radius 1 holds the three edge grains whole; (3, 2) is inside
    // the polygon and (6, 2) outside the circle.
    CHECK(grain_area_outside_polygon(sq, 4, 2, 1, g, 800) == Approx(3 * half).epsilon(5e-3));
    // Two overlapping grains outside count their union once.
    std::vector<Disk> two{{4.5, 2, 0.2}, {4.5, 2, 0.2}};
    CHECK(grain_area_outside_polygon(sq, 4, 2, 1, two, 800) ==
          Approx(std::numbers::pi * 0.04).epsilon(5e-3));
    CHECK(grain_area_outside_polygon(sq, 2, 2, 1, g, 400) == 0); // the circle is inside
}

TEST_CASE("polygon mask and Eq. 13 on a synthetic lattice") {
    LiquidField f;
    f.nx = 200;
    f.ny = 150;
    f.dx = 10e-6;
    f.origin_x = -3e-4;
    f.origin_y = 1e-4;
    const size_t n = f.nx * f.ny;
    f.pressure_change.resize(n);
    f.velocity.assign(2 * n, 0);
    f.node_kind.assign(n, uint8_t(mush::exchange::NodeKind::Liquid));
    // A circle of radius 0.5 mm centred at (0.7, 0.85) mm, as a 256-gon.
    const double cx = 0.7e-3, cy = 0.85e-3, R = 0.5e-3;
    const auto poly = regular_polygon(256, R, cx, cy);
    // dp = 50 Pa + 1e6 Pa/m * (x - cx) inside, 1e4 Pa outside; a wall column through the centre
    // (x index of cx) carries 1e9 Pa and must be skipped.
    const size_t wall_i = size_t(std::lround((cx - f.origin_x) / f.dx - 0.5));
    long inside_expected = 0;
    for (size_t j = 0; j < f.ny; ++j)
        for (size_t i = 0; i < f.nx; ++i) {
            const double x = f.node_x(i), y = f.node_y(j);
            const bool in = std::hypot(x - cx, y - cy) < R;
            const size_t k = j * f.nx + i;
            f.pressure_change[k] = in ? 50 + 1e6 * (x - cx) : 1e4;
            if (i == wall_i) {
                f.node_kind[k] = uint8_t(mush::exchange::NodeKind::MovingWall);
                f.pressure_change[k] = 1e9;
            }
            inside_expected += in && i != wall_i;
        }
    const auto mask = polygon_mask(f, poly);
    long masked = 0;
    for (auto m : mask)
        masked += m;
    // The 256-gon differs from the circle by ~R (1 - cos(pi/256)) ~ 4e-5 R: a node or two.
    const double area_nodes = std::numbers::pi * R * R / (f.dx * f.dx);
    CHECK(double(masked) == Approx(area_nodes).epsilon(0.01));
    const auto mp = mean_pressure_change(f, poly);
    CHECK(std::abs(mp.nodes - inside_expected) <= 4);
    // Symmetric nodes about cx (the centre column is the wall): the linear part averages to ~0.
    CHECK(mp.mean_Pa == Approx(50).margin(0.5));
    // Speed map: |u| / v.
    f.velocity[0] = 3e-6;
    f.velocity[1] = 4e-6;
    const auto sp = speed_over_plate_speed(f, 1e-6);
    CHECK(sp[0] == Approx(5.0));
    CHECK(std::isnan(sp[wall_i]));
}

TEST_CASE("M by least squares through the origin, and the e - ln p' line") {
    const std::vector<double> p{1, 2, 3};
    const std::vector<double> q{0.5, 0.9, 1.6};
    const auto f = fit_stress_ratio(p, q);
    CHECK(f.slope == Approx(7.1 / 14).epsilon(1e-12)); // sum pq / sum p^2
    CHECK(f.points == 3);
    std::vector<double> pp, qq, ee;
    for (int k = 1; k <= 20; ++k) {
        const double x = 1e-4 * k;
        pp.push_back(x);
        qq.push_back(0.428 * x * (1 + ((k % 2) ? 0.01 : -0.01)));
        ee.push_back(0.12 - 0.015 * std::log(x));
    }
    CHECK(fit_stress_ratio(pp, qq).slope == Approx(0.428).epsilon(2e-3));
    const auto c = fit_critical_state_line(pp, ee);
    CHECK(c.gamma == Approx(0.12).epsilon(1e-10));
    CHECK(c.lambda == Approx(0.015).epsilon(1e-10));
    CHECK(c.r2 == Approx(1.0).epsilon(1e-12));
    CHECK(fit_stress_ratio(pp, qq).ratio_cv == Approx(0.01).epsilon(1e-9)); // +-1% about 0.428
    CHECK_THROWS(fit_stress_ratio({1}, {1}));
    CHECK_THROWS(fit_critical_state_line({-1, 0}, {0.1, 0.2}));
}

TEST_CASE("a steady state: q/p' constant to 2%, p' nearly constant: r2 is low, ratio_cv says 2%") {
    // What a late, steady window looks like (case B at scale 1: R^2 0.09, q/p' within 5%):
    // p' wanders by 1% and q/p' by 2%, so q varies by no more than its scatter about M p'.
    std::vector<double> p, q;
    for (int k = 0; k < 40; ++k) {
        const double pk = 3e-5 * (1 + 0.01 * std::sin(0.7 * k));
        p.push_back(pk);
        q.push_back(0.4 * pk * (1 + 0.02 * ((k % 2) ? 1 : -1)));
    }
    const auto f = fit_stress_ratio(p, q);
    CHECK(f.slope == Approx(0.4).epsilon(2e-3));
    CHECK(f.r2 < 0.5);                               // the line "explains" little of q's spread
    CHECK(f.ratio_cv == Approx(0.02).epsilon(1e-9)); // and yet q/p' is constant to 2%
}

TEST_CASE("force balance: bin means and the late half's shares of the plate's push") {
    // 2 d of travel at d = 100 um, one row per 0.01 d: the plate pushes 4 N, the membrane holds
    // 3, the liquid 1 - 0.25 u/d (its late half's mean: 1 - 0.25 * 1.5 = 0.625), the walls
    // nothing; the rest accelerates the grains.
    TimeSeries ts;
    const double d = 100e-6;
    for (int k = 0; k <= 200; ++k) {
        const double ud = 0.01 * k;
        ts.columns["plate_displacement_m"].push_back(ud * d);
        ts.columns["plate_fy_N"].push_back(4.0);
        ts.columns["membrane_fy_N"].push_back(-3.0);
        ts.columns["other_walls_fy_N"].push_back(0.0);
        ts.columns["liquid_fy_N"].push_back(-(1 - 0.25 * ud));
    }
    const auto fb = force_balance(ts, d, 0.5);
    REQUIRE(fb);
    REQUIRE(fb->u_over_d.size() == 4);
    CHECK(fb->u_over_d[0] == Approx(0.25));
    CHECK(fb->membrane_N[2] == Approx(-3.0));
    CHECK(fb->liquid_N[0] == Approx(-(1 - 0.25 * 0.245)).epsilon(1e-9)); // rows 0-49: mean u/d 0.245
    CHECK(fb->late_plate_N == Approx(4.0));
    CHECK(fb->share_membrane == Approx(0.75));
    CHECK(fb->share_liquid == Approx(0.625 / 4).epsilon(1e-9));
    CHECK(fb->share_walls == Approx(0.0).margin(1e-12));
    CHECK(fb->imbalance == Approx(1 - 0.75 - 0.625 / 4).epsilon(1e-9));
    // A time series without the columns (another DEM executable, an older run): no balance.
    TimeSeries old;
    old.columns["plate_displacement_m"] = {0, 1e-4};
    CHECK_FALSE(force_balance(old, d));
}

// A closed box with sliding walls (lid-driven cavity, lid and the opposite wall moving) keeps its
// mass to round-off: the moving bounce-back's momentum terms cancel wherever the wall's links do.
#include "lbm/solver.hpp"

#include <catch2/catch.hpp>

using namespace mush::lbm;
using mush::exchange::NodeKind;

namespace {
SolverParameters box(size_t n, CollisionModel c) {
    SolverParameters p;
    p.nx = p.ny = n;
    p.dx = 1e-4;
    p.rho0 = 1000;
    p.viscosity = 1e-3;
    p.thickness = 1e-4;
    p.dt = Units::dt_for_tau(0.7, p.dx, p.rho0, p.viscosity);
    p.collision = c;
    return p;
}
} // namespace

TEST_CASE("closed box with moving walls conserves mass to 1e-12 over 1e4 steps") {
    for (CollisionModel c : {CollisionModel::TRT, CollisionModel::BGK}) {
        const size_t n = 64;
        Solver s(box(n, c));
        std::vector<NodeKind> kind(n * n, NodeKind::Liquid);
        std::vector<double> eps(n * n, 0.0), us(2 * n * n, 0.0);
        const double u = 0.05 * s.units().velocity_scale();
        for (size_t i = 0; i < n; ++i)
            kind[i * n] = kind[i * n + n - 1] = NodeKind::FixedWall;
        // the sliding walls own the corners, so each liquid node next to them sees both
        // diagonal links on the same moving wall
        for (size_t i = 0; i < n; ++i) {
            kind[i] = NodeKind::MovingWall; // bottom slides left
            us[2 * i] = -u;
            kind[(n - 1) * n + i] = NodeKind::MovingWall; // lid slides right
            us[2 * ((n - 1) * n + i)] = u;
        }
        // a partially saturated disk in the middle, spinning in place (eps from 0 to 1)
        for (size_t y = 0; y < n; ++y)
            for (size_t x = 0; x < n; ++x) {
                const double r = std::hypot(x - 31.5, y - 31.5);
                if (r < 8) {
                    eps[y * n + x] = std::clamp(8.0 - r, 0.0, 1.0);
                    us[2 * (y * n + x)] = -0.01 * (y - 31.5) * s.units().velocity_scale() / 8;
                    us[2 * (y * n + x) + 1] = 0.01 * (x - 31.5) * s.units().velocity_scale() / 8;
                }
            }
        s.set_solid(eps, us);
        s.set_node_kind(kind);
        const double m0 = s.total_mass();
        s.run(10000);
        s.check_health();
        const double drift = std::abs(s.total_mass() - m0) / m0;
        INFO("collision " << (c == CollisionModel::TRT ? "TRT" : "BGK") << " drift " << drift);
        CHECK(drift < 1e-12);
        CHECK(s.max_speed() > 0.1 * u); // the walls did drive a flow
    }
}

TEST_CASE("a lid that ends against fixed walls keeps the box's mass: the wall's density is "
          "rho0") {
    // The lid-driven cavity as it is usually drawn: the side walls own the corners, so the
    // liquid node under each end of the lid has one diagonal link on the lid and the other on
    // a wall at rest. With the moving-wall term weighted by the local density rho(x), the two
    // ends' terms (+U/6 and -U/6) met different densities and the mass drifted (the standalone
    // channel run, 64 x 64: +0.45% over 1e4 steps, never steady).
    const size_t n = 48;
    Solver s(box(n, CollisionModel::TRT));
    std::vector<NodeKind> kind(n * n, NodeKind::Liquid);
    std::vector<double> eps(n * n, 0.0), us(2 * n * n, 0.0);
    const double u = 0.05 * s.units().velocity_scale();
    for (size_t i = 0; i < n; ++i) {
        kind[(n - 1) * n + i] = NodeKind::MovingWall; // the lid slides right
        us[2 * ((n - 1) * n + i)] = u;
    }
    for (size_t j = 0; j < n; ++j)
        kind[j * n] = kind[j * n + n - 1] = NodeKind::FixedWall; // the sides own the corners
    s.set_solid(eps, us);
    s.set_node_kind(kind);
    const double m0 = s.total_mass();
    s.run(5000);
    s.check_health();
    const double drift = std::abs(s.total_mass() - m0) / m0;
    INFO("drift " << drift);
    CHECK(drift < 1e-12);
    CHECK(s.max_speed() > 0.1 * u);
}

// A closed box whose right part is solid zone (the outside of a membrane). The zone retreats by
// 8 columns (the sample dilates), then advances by 12 (it contracts). The liquid keeps its mass
// through both, so its mean pressure follows the area: dp = rho0 c_s^2 (A_0 / A - 1), suction
// on dilation. With neighbour-density conversion the uncovered nodes bring new mass and the mean
// pressure does not move.
TEST_CASE("solid zone that retreats and advances: mass kept, mean pressure follows the area") {
    const size_t n = 48;
    for (bool conserve : {true, false}) {
        SolverParameters p = box(n, CollisionModel::TRT);
        p.conserve_mass_on_conversion = conserve;
        Solver s(p);
        auto kinds = [&](size_t zone_from_x) {
            std::vector<NodeKind> k(n * n, NodeKind::Liquid);
            for (size_t y = 0; y < n; ++y)
                for (size_t x = 0; x < n; ++x)
                    if (x == 0 || y == 0 || y == n - 1 || x == n - 1)
                        k[y * n + x] = NodeKind::FixedWall;
                    else if (x >= zone_from_x)
                        k[y * n + x] = NodeKind::SolidZone;
            return k;
        };
        auto liquid_nodes = [&](size_t zone_from_x) { return double((n - 2) * (zone_from_x - 1)); };
        auto mean_dp = [&] {
            const auto dp = s.pressure_change();
            double sum = 0;
            size_t count = 0;
            for (size_t i = 0; i < n * n; ++i)
                if (s.is_liquid(i)) {
                    sum += dp[i];
                    ++count;
                }
            return sum / double(count);
        };
        std::vector<double> eps(n * n, 0.0), us(2 * n * n, 0.0);
        s.set_solid(eps, us);
        s.set_node_kind(kinds(30)); // set-up: no mass bookkeeping before the first step
        s.run(10);
        const double m0 = s.total_mass();
        const double K = s.units().pressure_scale(); // Pa per unit relative density
        s.set_node_kind(kinds(38));
        s.run(2000);
        const double dilated = mean_dp();
        s.set_node_kind(kinds(26));
        s.run(2000);
        const double contracted = mean_dp();
        const double drift = std::abs(s.total_mass() - m0) / m0;
        INFO((conserve ? "conserve-mass" : "neighbour-density") << ": mass drift " << drift
             << ", mean dp dilated " << dilated << " Pa, contracted " << contracted << " Pa");
        if (conserve) {
            CHECK(drift < 1e-12);
            CHECK(dilated == Approx(K * (liquid_nodes(30) / liquid_nodes(38) - 1)).epsilon(1e-9));
            CHECK(contracted ==
                  Approx(K * (liquid_nodes(30) / liquid_nodes(26) - 1)).epsilon(1e-9));
            CHECK(dilated < 0);
            CHECK(contracted > 0);
        } else {
            CHECK(drift > 0.05);
            CHECK(std::abs(dilated) < 1e-9 * K);
        }
    }
}

// A closed box with sliding walls (lid-driven cavity, lid and the opposite wall moving) keeps its
// mass to round-off: the moving bounce-back's momentum terms cancel pairwise on each wall.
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

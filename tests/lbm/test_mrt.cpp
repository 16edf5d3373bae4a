// MRT against the operators it contains: with the energy rates set to 1/tau it is TRT, and with
// the flux rate at 1/tau as well it is BGK (same populations to round-off, on a lattice with
// partially saturated nodes, a moving disk and a body force).
#include "lbm/geometry/disk.hpp"
#include "lbm/solver.hpp"

#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>

using namespace mush::lbm;

namespace {
SolverParameters lattice(double tau) {
    SolverParameters p;
    p.nx = p.ny = 40;
    p.dx = 40e-6;
    p.rho0 = 2948;
    p.viscosity = 1.99e-3;
    p.thickness = 180e-6;
    p.dt = Units::dt_for_tau(tau, p.dx, p.rho0, p.viscosity);
    p.edges = {Edge::Periodic, Edge::Periodic, Edge::Wall, Edge::Wall};
    p.body_acceleration = {0.3, 0.1};
    p.warn = [](const std::string&) {};
    return p;
}

// Largest |f_a - f_b| over all populations after 300 steps, relative to the largest |f_a|.
double difference(const SolverParameters& a, const SolverParameters& b) {
    std::vector<double> eps(40 * 40, 0.0), us(2 * 40 * 40, 0.0);
    add_disk({20 * a.dx, 18 * a.dx, 7.7 * a.dx, 2e-5, -1e-5, 3.0}, 40, 40, a.dx, true, false, eps,
             us);
    Solver sa(a), sb(b);
    sa.set_solid(eps, us);
    sb.set_solid(eps, us);
    sa.run(300);
    sb.run(300);
    double diff = 0, scale = 0;
    for (int i = 0; i < 9; ++i)
        for (size_t n = 0; n < sa.lattice().f[i].size(); ++n) {
            diff = std::max(diff, std::abs(sa.lattice().f[i][n] - sb.lattice().f[i][n]));
            scale = std::max(scale, std::abs(sa.lattice().f[i][n]));
        }
    return diff / scale;
}
} // namespace

TEST_CASE("MRT with its energy rates at 1/tau is TRT") {
    for (double tau : {0.6, 0.8, 1.3}) {
        SolverParameters trt = lattice(tau), mrt = lattice(tau);
        trt.collision = CollisionModel::TRT;
        mrt.collision = CollisionModel::MRT;
        mrt.mrt_s_e = mrt.mrt_s_eps = 1.0 / tau;
        CHECK(difference(trt, mrt) < 1e-12);
    }
}

TEST_CASE("MRT with every rate at 1/tau is BGK") {
    const double tau = 0.8;
    SolverParameters bgk = lattice(tau), mrt = lattice(tau);
    bgk.collision = CollisionModel::BGK;
    mrt.collision = CollisionModel::MRT;
    mrt.mrt_s_e = mrt.mrt_s_eps = 1.0 / tau;
    // Lambda = (tau - 1/2)^2 makes the flux rate 1/tau too
    mrt.trt_magic = (tau - 0.5) * (tau - 0.5);
    CHECK(difference(bgk, mrt) < 1e-12);
}

TEST_CASE("MRT with other energy rates is a different operator") {
    SolverParameters trt = lattice(0.8), mrt = lattice(0.8);
    trt.collision = CollisionModel::TRT;
    mrt.collision = CollisionModel::MRT; // Lallemand & Luo's 1.64 and 1.54
    CHECK(difference(trt, mrt) > 1e-8);
}

TEST_CASE("MRT rates outside (0, 2) are refused naming the key") {
    SolverParameters p = lattice(0.8);
    p.collision = CollisionModel::MRT;
    p.mrt_s_e = 2.5;
    CHECK_THROWS_WITH(Solver(p), Catch::Contains("lbm.mrt_s_e") && Catch::Contains("(0, 2)"));
}

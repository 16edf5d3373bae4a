#include "common/error.hpp"
#include "lbm/geometry/disk.hpp"
#include "lbm/solver.hpp"

#include <catch2/catch.hpp>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <unistd.h>

using namespace mush::lbm;
using mush::exchange::NodeKind;

namespace {
SolverParameters small(size_t nx, size_t ny, double tau = 0.8) {
    SolverParameters p;
    p.nx = nx;
    p.ny = ny;
    p.dx = 40e-6;
    p.rho0 = 2948;
    p.viscosity = 1.99e-3;
    p.thickness = 180e-6;
    p.dt = Units::dt_for_tau(tau, p.dx, p.rho0, p.viscosity);
    p.edges = {Edge::Periodic, Edge::Periodic, Edge::Wall, Edge::Wall};
    p.warn = [](const std::string&) {};
    return p;
}
} // namespace

TEST_CASE("liquid at rest stays at rest, dp = 0, no force") {
    Solver s(small(20, 10));
    s.run(50);
    for (double dp : s.pressure_change())
        CHECK(std::abs(dp) < 1e-9);
    for (double v : s.velocity())
        CHECK(std::abs(v) < 1e-15);
}

TEST_CASE("a one-sided wall in liquid at rest feels no force: the wall force is of the "
          "pressure change") {
    // A row of fixed-wall nodes on the south edge wall: liquid above it only. The momentum
    // exchange with the full populations gave each node rho0 c_s^2 dx t (the lattice's own
    // reference pressure), which changes with dt.
    const size_t nx = 12, ny = 8;
    Solver s(small(nx, ny));
    std::vector<NodeKind> kind(nx * ny, NodeKind::Liquid);
    for (size_t i = 0; i < nx; ++i)
        kind[i] = NodeKind::FixedWall;
    s.set_node_kind(kind);
    s.run(20);
    const auto f = s.hydro_force();
    const double reference = s.units().pressure_scale() * 40e-6 * 180e-6; // rho0 c_s^2 dx t
    REQUIRE(reference > 1e-9);
    for (size_t i = 0; i < nx; ++i) {
        CHECK(std::abs(f[2 * i]) < 1e-12 * reference);
        CHECK(std::abs(f[2 * i + 1]) < 1e-12 * reference);
    }
    // A pressure change dp on it pushes with dp dx t (the gauge pressure the solver reports).
    s.initialise_uniform(2948 * 1.001, 0, 0);
    s.set_node_kind(kind);
    s.step();
    const auto g = s.hydro_force();
    const double dp = s.pressure_change()[5 * nx + 5];
    CHECK(g[2 * 5 + 1] == Approx(-dp * 40e-6 * 180e-6).epsilon(2e-3));
}

TEST_CASE("bad initial velocities and Zou-He edge values are refused") {
    Solver s(small(8, 8));
    std::vector<double> rho(64, 2948.0), u(128, 0.0);
    u[7] = std::nan("");
    CHECK_THROWS_WITH(s.initialise(rho, u),
                      Catch::Contains("node 3") && Catch::Contains("must be finite"));
    u[7] = 1.5 * s.units().velocity_scale(); // faster than a lattice spacing per step
    CHECK_THROWS_WITH(s.initialise(rho, u), Catch::Contains("below one lattice spacing"));
    SolverParameters p = small(8, 8);
    p.edges = {Edge::ZouHePressure, Edge::Outflow, Edge::Wall, Edge::Wall};
    p.edge_value = {-1.01 * s.units().pressure_scale(), 0, 0, 0}; // a negative density
    CHECK_THROWS_WITH(Solver(p), Catch::Contains("lbm.edge_west_value") &&
                                     Catch::Contains("above -rho0 c_s^2"));
    p.edge_value = {std::nan(""), 0, 0, 0};
    CHECK_THROWS_WITH(Solver(p), Catch::Contains("must be finite"));
    p.edges = {Edge::ZouHeVelocity, Edge::Outflow, Edge::Wall, Edge::Wall};
    p.edge_value = {0.0, 0, 0, 0};
    {
        const Solver probe(p);
        p.edge_value = {probe.units().velocity_scale(), 0, 0, 0}; // lattice speed 1
    }
    CHECK_THROWS_WITH(Solver(p), Catch::Contains("speed of sound"));
    // Two Zou-He edges that meet at a corner: neither condition could hold at its node.
    p.edges = {Edge::ZouHePressure, Edge::Outflow, Edge::ZouHePressure, Edge::Wall};
    p.edge_value = {0.0, 0, 0, 0};
    CHECK_THROWS_WITH(Solver(p), Catch::Contains("lbm.edge_west and lbm.edge_south") &&
                                     Catch::Contains("meet at a corner"));
    p.edges = {Edge::Wall, Edge::ZouHeVelocity, Edge::Wall, Edge::ZouHePressure};
    CHECK_THROWS_WITH(Solver(p), Catch::Contains("lbm.edge_east and lbm.edge_north"));
    p.edges = {Edge::ZouHePressure, Edge::ZouHeVelocity, Edge::Wall, Edge::Wall};
    CHECK_NOTHROW(Solver(p));
}

TEST_CASE("pressure change is (rho - rho0) c_s^2 in Pa (Eq. 10)") {
    Solver s(small(8, 8));
    s.initialise_uniform(2948 * 1.001, 0, 0);
    const auto dp = s.pressure_change();
    const double cs2 = s.units().sound_speed_squared();
    CHECK(dp[10] == Approx(2948 * 0.001 * cs2).epsilon(1e-9));
}

TEST_CASE("a disk moving with the liquid feels no force") {
    const size_t n = 48;
    SolverParameters p = small(n, n);
    p.edges = {Edge::Periodic, Edge::Periodic, Edge::Periodic, Edge::Periodic};
    Solver s(p);
    const double u = 0.02 * s.units().velocity_scale();
    s.initialise_uniform(p.rho0, u, 0.3 * u);
    for (int k = 0; k < 200; ++k) {
        std::vector<double> eps(n * n, 0.0), us(2 * n * n, 0.0);
        Disk d{(20 + 0.02 * k) * p.dx, 24.3 * p.dx, 7.3 * p.dx, u, 0.3 * u, 0.0};
        add_disk(d, n, n, p.dx, true, true, eps, us);
        s.set_solid(eps, us);
        s.step();
    }
    const auto f = s.total_hydro_force();
    // Stokes-scale reference: mu U t per node spacing -> a force of order 1e-9 N here
    const double scale = p.viscosity * u * p.thickness;
    CHECK(std::abs(f[0]) < 1e-10 * scale);
    CHECK(std::abs(f[1]) < 1e-10 * scale);
}

// A periodic box of uniformly partially saturated nodes, solid at rest (eps, B uniform).
namespace {
Solver uniform_psm_box(SolverParameters p, double eps, double solid_ux) {
    const size_t n = p.nx * p.ny;
    Solver s(p);
    std::vector<double> e(n, eps), us(2 * n, 0.0);
    for (size_t m = 0; m < n; ++m)
        us[2 * m] = solid_ux;
    s.set_solid(e, us);
    return s;
}
} // namespace

TEST_CASE("a forced partially saturated node passes the liquid's share of the body force, "
          "(1 - B) rho g, to its solid") {
    // At steady state nothing accelerates, so the solid takes all the momentum the force puts
    // in: (1 - B) rho0 g dx^2 t per node. Guo's shift inside the (1 - B)-weighted collision
    // once made it (1 - B) rho g (1 - B omega / 2): 0.88 of it here.
    const size_t n = 8;
    SolverParameters p = small(n, n);
    p.edges = {Edge::Periodic, Edge::Periodic, Edge::Periodic, Edge::Periodic};
    const double g = 0.5; // m/s^2
    p.body_acceleration = {g, 0.0};
    const double eps = 0.5;
    Solver s = uniform_psm_box(p, eps, 0.0);
    s.run(400);
    const double b = psm_weight(p.psm_weighting, eps, s.units().tau());
    const double expected = (1 - b) * p.rho0 * g * p.dx * p.dx * p.thickness * double(n * n);
    const auto f = s.total_hydro_force();
    CHECK(f[0] == Approx(expected).epsilon(1e-9));
    CHECK(std::abs(f[1]) < 1e-12 * expected);
}

TEST_CASE("a grain moving with the liquid takes no push from the Hele-Shaw friction on it") {
    // The liquid at the solid's velocity U: the PSM exchange B (rho u_s - j) is zero, whatever
    // the friction does to the liquid in the step. With the solid operator's fluid equilibrium
    // at Guo's shifted velocity it was -B F / 2 = B (1 - B) a rho U / 2, 2% of the exchange of a
    // solid at rest in the same liquid.
    const size_t n = 8;
    SolverParameters p = small(n, n);
    p.edges = {Edge::Periodic, Edge::Periodic, Edge::Periodic, Edge::Periodic};
    p.hele_shaw_gap = 200e-6;
    const double u = 1e-3 * p.dx / p.dt; // lattice speed 1e-3
    const double eps = 0.5;
    Solver moving = uniform_psm_box(p, eps, u);
    moving.initialise_uniform(p.rho0, u, 0.0);
    moving.step();
    Solver at_rest = uniform_psm_box(p, eps, 0.0);
    at_rest.initialise_uniform(p.rho0, u, 0.0);
    at_rest.step();
    const double reference = std::abs(at_rest.total_hydro_force()[0]);
    REQUIRE(reference > 0);
    CHECK(std::abs(moving.total_hydro_force()[0]) < 1e-12 * reference);
    CHECK(std::abs(moving.total_hydro_force()[1]) < 1e-12 * reference);
}

TEST_CASE("checkpoint restarts bit for bit") {
    const size_t n = 32;
    SolverParameters p = small(n, n);
    p.body_acceleration = {0.5, 0.0};
    std::vector<double> eps(n * n, 0.0), us(2 * n * n, 0.0);
    add_disk({16 * p.dx, 16 * p.dx, 5.5 * p.dx, 1e-4, 0, 0}, n, n, p.dx, true, false, eps, us);
    Solver a(p);
    a.set_solid(eps, us);
    a.run(100);
    const auto file = std::filesystem::temp_directory_path() /
                      ("mush-lbm-ckpt-" + std::to_string(getpid()) + ".h5");
    a.write_checkpoint(file);
    a.run(100);
    Solver b(p);
    b.read_checkpoint(file);
    CHECK(b.step_count() == 100);
    b.run(100);
    for (int i = 0; i < 9; ++i)
        CHECK(a.lattice().f[i] == b.lattice().f[i]);
    CHECK(a.hydro_force() == b.hydro_force());
    std::filesystem::remove(file);
}

TEST_CASE("NaN and runaway density stop the run naming step, node and value") {
    Solver s(small(16, 8));
    s.run(3);
    // Drive the density away at one node through a checkpoint-free route: a huge initial field.
    std::vector<double> rho(16 * 8, 2948), vel(2 * 16 * 8, 0.0);
    rho[3 * 16 + 5] = 2948 * 1.9;
    s.initialise(rho, vel);
    try {
        s.check_health();
        FAIL("no failure");
    } catch (const mush::RuntimeFailure& e) {
        const std::string m = e.what();
        CHECK(m.find("step 0") != std::string::npos);
        CHECK(m.find("node (5, 3)") != std::string::npos);
        CHECK(m.find("5601") != std::string::npos); // 1.9 * 2948 kg/m^3
    }
}

TEST_CASE("bad geometry input is refused") {
    Solver s(small(8, 8));
    std::vector<double> eps(64, 0.0), us(128, 0.0);
    eps[9] = 1.5;
    CHECK_THROWS_AS(s.set_solid(eps, us), mush::InputError);
    std::vector<double> short_eps(10);
    CHECK_THROWS_AS(s.set_solid(short_eps, us), mush::InputError);
    SolverParameters p = small(8, 8);
    p.edges = {Edge::Periodic, Edge::Wall, Edge::Wall, Edge::Wall};
    CHECK_THROWS_AS(Solver(p), mush::InputError);
}

TEST_CASE("the AVX-512, AVX2 and baseline builds of the sweep agree bit for bit") {
    const size_t n = 40;
    SolverParameters p = small(n, n);
    p.body_acceleration = {0.3, 0.1};
    std::vector<double> eps(n * n, 0.0), us(2 * n * n, 0.0);
    add_disk({20 * p.dx, 18 * p.dx, 7.7 * p.dx, 2e-5, -1e-5, 3.0}, n, n, p.dx, true, false, eps,
             us);
    // the three collision models, then TRT with the Hele-Shaw friction (its own loop variant)
    for (int pass = 0; pass < 4; ++pass) {
        p.collision = pass == 1 ? CollisionModel::BGK
                      : pass == 2 ? CollisionModel::MRT
                                  : CollisionModel::TRT;
        p.hele_shaw_gap = pass == 3 ? 3 * p.dx : 0.0;
        INFO("pass " << pass);
        Solver fast(p); // the widest build this CPU runs
        setenv("MUSH_LBM_NO_AVX512", "1", 1);
        Solver avx2(p);
        unsetenv("MUSH_LBM_NO_AVX512");
        setenv("MUSH_LBM_NO_AVX2", "1", 1);
        Solver base(p);
        unsetenv("MUSH_LBM_NO_AVX2");
        for (Solver* s : {&fast, &avx2, &base}) {
            s->set_solid(eps, us);
            s->run(200);
        }
        for (int i = 0; i < 9; ++i) {
            CHECK(fast.lattice().f[i] == base.lattice().f[i]);
            CHECK(avx2.lattice().f[i] == base.lattice().f[i]);
        }
        CHECK(fast.hydro_force() == base.hydro_force());
        CHECK(avx2.hydro_force() == base.hydro_force());
    }
}

TEST_CASE("a solid zone that moves: nodes turning liquid start at their neighbours' density") {
    for (bool conserve : {false, true}) {
        const size_t n = 32;
        SolverParameters p = small(n, n);
        p.conserve_mass_on_conversion = conserve;
        Solver s(p);
        std::vector<NodeKind> kind(n * n, NodeKind::Liquid);
        for (size_t y = 0; y < n; ++y)
            for (size_t x = 20; x < n; ++x)
                kind[y * n + x] = NodeKind::SolidZone;
        s.set_node_kind(kind);
        std::vector<double> rho(n * n, p.rho0 * 1.002), vel(2 * n * n, 0.0);
        s.initialise(rho, vel);
        s.run(20);
        const double m0 = s.total_mass();
        for (size_t y = 0; y < n; ++y)
            kind[y * n + 20] = NodeKind::Liquid; // the membrane retreats by one node
        s.set_node_kind(kind);
        const auto d = s.density();
        INFO((conserve ? "conserve-mass" : "neighbour-density"));
        CHECK(d[5 * n + 20] == Approx(d[5 * n + 19]).epsilon(1e-4));
        if (conserve) // the same mass over 21 columns instead of 20
            CHECK(s.total_mass() == Approx(m0).epsilon(1e-13));
        else // mass grew by one column at about the neighbours' density
            CHECK(s.total_mass() - m0 == Approx(m0 / 20).epsilon(1e-3));
        s.run(50);
        s.check_health();
        CHECK(s.pressure_change()[5 * n + 25] == 0.0); // solid zone reports no pressure change
    }
}

TEST_CASE("Zou-He pressure edges drive Poiseuille flow with the right flux") {
    const size_t nx = 48, ny = 16;
    SolverParameters p = small(nx, ny, 0.9);
    p.edges = {Edge::ZouHePressure, Edge::ZouHePressure, Edge::Wall, Edge::Wall};
    Solver probe(p);
    // a pressure drop that gives u_max ~ 0.005 lattice: dp = 8 mu u_max L / H^2
    const double H = ny * p.dx, L = (nx - 1) * p.dx;
    const double umax = 0.005 * probe.units().velocity_scale();
    const double dp = 8.0 * p.viscosity * umax * L / (H * H);
    p.edge_value = {dp, 0.0, 0, 0};
    Solver s(p);
    s.run(6000);
    s.check_health();
    const auto v = s.velocity();
    const size_t x = nx / 2;
    // the local pressure gradient at mid-channel sets the local parabola
    const auto pc = s.pressure_change();
    const double G = -(pc[(ny / 2) * nx + x + 1] - pc[(ny / 2) * nx + x - 1]) / (2 * p.dx);
    double err = 0, ref = 0;
    for (size_t y = 0; y < ny; ++y) {
        const double yy = (y + 0.5) * p.dx;
        const double exact = G / (2 * p.viscosity) * yy * (H - yy) / (s.density()[y * nx + x] / p.rho0);
        err = std::max(err, std::abs(v[2 * (y * nx + x)] - exact));
        ref = std::max(ref, exact);
    }
    INFO("max error " << err / ref << ", G " << G << " vs mean " << dp / L);
    CHECK(err / ref < 0.01);
    CHECK(G == Approx(dp / L).epsilon(0.05));
}

TEST_CASE("an outflow edge beside a periodic axis: the flow does not depend on where the "
          "period starts") {
    // Periodic in x (or y), driven from a Zou-He pressure edge to an outflow edge across it,
    // past a block of wall nodes. The same block half a period along gives the same flow,
    // shifted, only if the outflow's corner ghosts are the outlet values of their periodic
    // images: node (0, ny - 1) of a north outlet pulls f8 from the corner ghost (-1, ny).
    // (Filled from the nearest corner node instead, until session 28, the two flows differed
    // by 6e-3 of the largest speed with periodic x; periodic y was right before, its rows
    // being copied after the west and east outlets, and is checked here as the control.)
    const size_t n_along = 24, n_across = 16;
    for (bool along_x : {true, false}) {
        const size_t nx = along_x ? n_along : n_across, ny = along_x ? n_across : n_along;
        SolverParameters p = small(nx, ny);
        if (along_x)
            p.edges = {Edge::Periodic, Edge::Periodic, Edge::ZouHePressure, Edge::Outflow};
        else
            p.edges = {Edge::ZouHePressure, Edge::Outflow, Edge::Periodic, Edge::Periodic};
        const double dp = 1e-3 * Solver(small(8, 8)).units().pressure_scale();
        p.edge_value = {along_x ? 0.0 : dp, 0, along_x ? dp : 0.0, 0};
        // u at (along, across) in the frame of the flow: along the periodic axis, across it
        auto run = [&](size_t start) {
            Solver s(p);
            std::vector<NodeKind> kind(nx * ny, NodeKind::Liquid);
            for (size_t a = 0; a < 4; ++a)
                for (size_t c = 5; c < 8; ++c) {
                    const size_t al = (start + n_along - 2 + a) % n_along;
                    kind[along_x ? c * nx + al : al * nx + c] = NodeKind::FixedWall;
                }
            s.set_node_kind(kind);
            s.run(300);
            return s.velocity();
        };
        const auto u0 = run(0), u1 = run(n_along / 2);
        double largest = 0, worst = 0;
        for (size_t al = 0; al < n_along; ++al)
            for (size_t c = 0; c < n_across; ++c) {
                const size_t shifted = (al + n_along / 2) % n_along;
                const size_t i = along_x ? c * nx + al : al * nx + c;
                const size_t j = along_x ? c * nx + shifted : shifted * nx + c;
                for (int k = 0; k < 2; ++k) {
                    largest = std::max(largest, std::abs(u0[2 * i + k]));
                    worst = std::max(worst, std::abs(u0[2 * i + k] - u1[2 * j + k]));
                }
            }
        INFO((along_x ? "periodic x, outflow north" : "periodic y, outflow east")
             << ": largest speed " << largest << " m/s, largest difference " << worst);
        REQUIRE(largest > 0);
        CHECK(worst <= 1e-12 * largest);
    }
}

TEST_CASE("Zou-He velocity inlet delivers its mass flux") {
    const size_t nx = 40, ny = 12;
    SolverParameters p = small(nx, ny, 0.8);
    p.edges = {Edge::ZouHeVelocity, Edge::ZouHePressure, Edge::Wall, Edge::Wall};
    Solver probe(p);
    const double uin = 0.01 * probe.units().velocity_scale();
    p.edge_value = {uin, 0.0, 0, 0};
    Solver s(p);
    s.run(5000);
    s.check_health();
    const auto v = s.velocity();
    const auto r = s.density();
    double flux_in = 0, flux_mid = 0;
    for (size_t y = 0; y < ny; ++y) {
        flux_in += r[y * nx] * v[2 * (y * nx)];
        flux_mid += r[y * nx + nx / 2] * v[2 * (y * nx + nx / 2)];
    }
    CHECK(v[2 * (5 * nx)] == Approx(uin).epsilon(1e-9));
    CHECK(flux_mid == Approx(flux_in).epsilon(1e-3));
}

TEST_CASE("Zou-He edges on the south and north are the west and east ones turned by 90 degrees") {
    // A channel along x (velocity inlet west, pressure outlet east, walls south and north) turned
    // a quarter turn either way: inlet south with +u, outlet north; inlet north with -u, outlet
    // south. D2Q9 and the bounce-back walls turn with it, so the fields must be the same to
    // round-off, node for node (a wrong population, sign or ghost slot shows at 1e-3 and more).
    const size_t L = 40, W = 12;
    SolverParameters a = small(L, W, 0.8);
    a.edges = {Edge::ZouHeVelocity, Edge::ZouHePressure, Edge::Wall, Edge::Wall};
    const double uin = 0.01 * Solver(a).units().velocity_scale();
    const double dp_out = 0.02 * Solver(a).units().pressure_scale();
    a.edge_value = {uin, dp_out, 0, 0};
    Solver sa(a);
    sa.run(3000);
    sa.check_health();
    const auto va = sa.velocity();
    const auto pa = sa.pressure_change();
    double largest = 0;
    for (double v : va)
        largest = std::max(largest, std::abs(v));
    REQUIRE(largest > 0.5 * uin);
    for (const bool north_inlet : {false, true}) {
        SolverParameters b = small(W, L, 0.8);
        b.edges =
            north_inlet
                ? std::array{Edge::Wall, Edge::Wall, Edge::ZouHePressure, Edge::ZouHeVelocity}
                : std::array{Edge::Wall, Edge::Wall, Edge::ZouHeVelocity, Edge::ZouHePressure};
        b.edge_value =
            north_inlet ? std::array{0.0, 0.0, dp_out, -uin} : std::array{0.0, 0.0, uin, dp_out};
        Solver sb(b);
        sb.run(3000);
        sb.check_health();
        const auto vb = sb.velocity();
        const auto pb = sb.pressure_change();
        double worst_u = 0, worst_p = 0;
        for (size_t y = 0; y < W; ++y)
            for (size_t x = 0; x < L; ++x) {
                const size_t i = y * L + x;
                // +90 degrees: (x, y) -> (W-1-y, x), u -> (-uy, ux); -90: (y, L-1-x), (uy, -ux)
                const size_t j = north_inlet ? (L - 1 - x) * W + y : x * W + (W - 1 - y);
                const double ux = north_inlet ? va[2 * i + 1] : -va[2 * i + 1];
                const double uy = north_inlet ? -va[2 * i] : va[2 * i];
                worst_u =
                    std::max({worst_u, std::abs(vb[2 * j] - ux), std::abs(vb[2 * j + 1] - uy)});
                worst_p = std::max(worst_p, std::abs(pb[j] - pa[i]));
            }
        INFO((north_inlet ? "inlet north" : "inlet south")
             << ": largest speed " << largest << " m/s, largest difference " << worst_u
             << " m/s, pressure " << worst_p << " Pa");
        CHECK(worst_u <= 1e-10 * largest);
        CHECK(worst_p <= 1e-10 * dp_out);
    }
}

TEST_CASE("an outflow edge beside a wall row inside the lattice: Couette flow stays exact") {
    // Plane Couette flow between the south edge (a wall at rest) and a lid row of moving-wall
    // nodes inside the lattice, open at west and east. Half-way bounce-back puts the walls at
    // y = -1/2 and y = ny - 3/2, and the profile between them is linear, uniform in x, to
    // round-off. The outflow ghosts beyond the lid's ends were filled from the lid node's own
    // (unused) populations as if it were liquid, and the liquid nodes under the lid's ends pulled
    // from them (found by a review: 1e-2 of U there).
    const size_t nx = 32, ny = 12;
    SolverParameters p = small(nx, ny, 0.8);
    p.edges = {Edge::Outflow, Edge::Outflow, Edge::Wall, Edge::Wall};
    Solver s(p);
    const double u = 0.02 * s.units().velocity_scale();
    std::vector<NodeKind> kind(nx * ny, NodeKind::Liquid);
    std::vector<double> eps(nx * ny, 0.0), us(2 * nx * ny, 0.0);
    for (size_t x = 0; x < nx; ++x) {
        kind[(ny - 1) * nx + x] = NodeKind::MovingWall;
        us[2 * ((ny - 1) * nx + x)] = u;
    }
    s.set_solid(eps, us);
    s.set_node_kind(kind);
    s.run(6000);
    s.check_health();
    const auto v = s.velocity();
    double worst = 0;
    for (size_t y = 0; y + 1 < ny; ++y)
        for (size_t x = 0; x < nx; ++x) {
            const double exact = u * (double(y) + 0.5) / double(ny - 1);
            worst = std::max(
                {worst, std::abs(v[2 * (y * nx + x)] - exact), std::abs(v[2 * (y * nx + x) + 1])});
        }
    INFO("largest deviation from the linear profile " << worst / u << " of the lid's speed");
    CHECK(worst <= 1e-9 * u);
}

TEST_CASE("a restart reports the force of the step its checkpoint was written after") {
    // The force on partially saturated nodes is what the last step gave; a restart that
    // reports before it steps (mush-lbm's first row) read 0 there until 2026-12-25.
    const size_t n = 24;
    SolverParameters p = small(n, n);
    p.edges = {Edge::Periodic, Edge::Periodic, Edge::Periodic, Edge::Periodic};
    p.body_acceleration = {1e-3, 0.0};
    Solver a(p);
    std::vector<double> eps(n * n, 0.0), us(2 * n * n, 0.0);
    for (size_t y = 8; y < 16; ++y)
        for (size_t x = 8; x < 16; ++x)
            eps[y * n + x] = 0.5;
    a.set_solid(eps, us);
    a.run(20);
    const auto before = a.hydro_force();
    const auto file = std::filesystem::temp_directory_path() /
                      ("mush-lbm-ckpt-force-" + std::to_string(getpid()) + ".h5");
    a.write_checkpoint(file);
    Solver b(p);
    b.read_checkpoint(file);
    const auto after = b.hydro_force();
    REQUIRE(std::abs(before[2 * (12 * n + 12)]) > 0);
    CHECK(after == before);
    std::filesystem::remove(file);
}

TEST_CASE("a checkpoint refuses a restart with other physics, naming the option") {
    const size_t n = 16;
    SolverParameters p = small(n, n);
    Solver a(p);
    a.run(5);
    const auto file = std::filesystem::temp_directory_path() /
                      ("mush-lbm-ckpt-physics-" + std::to_string(getpid()) + ".h5");
    a.write_checkpoint(file);
    {
        Solver same(p); // the same physics continues
        same.read_checkpoint(file);
        CHECK(same.step_count() == 5);
    }
    auto refused = [&](SolverParameters q, const std::string& says) {
        Solver b(q);
        CHECK_THROWS_WITH(b.read_checkpoint(file), Catch::Contains(says));
    };
    SolverParameters q = p;
    q.collision = CollisionModel::MRT; // tau stays: only the record tells them apart
    refused(q, "lbm.collision = trt; this run has lbm.collision = mrt");
    q = p;
    q.trt_magic = 1.0 / 12.0;
    refused(q, "lbm.trt_magic");
    q = p;
    q.hele_shaw_gap = 200e-6;
    refused(q, "lbm.hele_shaw_gap = 0; this run has lbm.hele_shaw_gap = 0.00020");
    q = p;
    q.incompressible = true;
    refused(q, "lbm.incompressible = false");
    q = p;
    q.edges[0] = q.edges[1] = Edge::Wall;
    refused(q, "lbm.edge_west = periodic; this run has lbm.edge_west = wall");
    q = p;
    q.body_acceleration = {0.5, 0.0}; // taken from the checkpoint over the run's until 2026-12-24
    refused(q, "body acceleration (0, 0) m/s^2; this run has (0.5");
    // The same tau at twice rho0 and viscosity read the populations at twice the mass (accepted
    // without a word until 2026-12-25), and at twice dx and four times dt at another scale.
    q = p;
    q.rho0 *= 2;
    q.viscosity *= 2;
    refused(q, "was written with lbm.rho0 = 2948 kg/m^3; this run has lbm.rho0 = 5896");
    q = p;
    q.dx *= 2;
    q.dt *= 4;
    refused(q, "was written with lbm.dx = 4.0000000000000003e-05 m");
    q = p;
    q.conserve_mass_on_conversion = false;
    refused(q, "lbm.node_conversion = conserve-mass; this run has lbm.node_conversion = "
               "neighbour-density");
    std::filesystem::remove(file);
}

// mush::darcy::Solver against closed forms: a Darcy column with a known flux, pressure diffusion
// in a compressible liquid, a uniform pack moving in a closed box, the force balance of the
// liquid, the Stokes-free limit of pure-liquid regions, permeability models and restart.
#include "common/error.hpp"
#include "darcy/solver.hpp"

#include <catch2/catch.hpp>
#include <cmath>
#include <filesystem>
#include <numbers>
#include <random>
#include <unistd.h>

using mush::darcy::Edge;
using mush::darcy::Parameters;
using mush::darcy::Permeability;
using mush::darcy::Solver;
using mush::exchange::NodeKind;

namespace {
Parameters column(size_t nx, size_t ny = 1) {
    Parameters p;
    p.nx = nx;
    p.ny = ny;
    p.dx = 40e-6;
    p.dt = 6.66e-4;
    p.viscosity = 1.7e-3;
    p.rho0 = 2787;
    p.thickness = 180e-6;
    p.permeability = Permeability::kozeny_carman(104e-6, 180);
    return p;
}
double max_rel(const std::vector<double>& a, const std::vector<double>& b) {
    double e = 0, s = 0;
    for (size_t i = 0; i < a.size(); ++i) {
        e = std::max(e, std::abs(a[i] - b[i]));
        s = std::max(s, std::abs(b[i]));
    }
    return e / s;
}
} // namespace

TEST_CASE("1D column with a prescribed flux follows Darcy's law exactly") {
    Parameters p = column(50);
    p.edges = {Edge::Velocity, Edge::Outflow, Edge::Wall, Edge::Wall};
    const double U = 2e-5; // m/s, mixture flux in at the west edge
    p.edge_value = {U, 0, 0, 0};
    for (double K_f : {0.0, 3.4}) { // incompressible, and compressible at its steady state
        p.bulk_modulus = K_f;
        p.dt = K_f > 0 ? 2.0 : 6.66e-4; // s; backward Euler: large steps to the steady state
        Solver s(p);
        const double eps = 0.4;
        s.set_solid(std::vector<double>(50, eps), std::vector<double>(100, 0.0));
        s.set_node_kind(std::vector<NodeKind>(50, NodeKind::PartiallySaturated));
        for (int k = 0; k < (K_f > 0 ? 300 : 1); ++k)
            s.step();
        const double k_perm = p.permeability(eps), L = 50 * p.dx;
        std::vector<double> want(50), fx(50),
            fwant(50, p.viscosity * U / k_perm * p.dx * p.dx * p.thickness);
        const auto dp = s.pressure_change();
        const auto f = s.hydro_force();
        for (size_t i = 0; i < 50; ++i) {
            want[i] = p.viscosity * U / k_perm * (L - (i + 0.5) * p.dx);
            fx[i] = f[2 * i];
        }
        INFO("bulk modulus " << K_f);
        // incompressible: exact but for the 1e-12 gauge storage
        CHECK(max_rel(dp, want) < (K_f > 0 ? 1e-6 : 1e-8));
        CHECK(max_rel(fx, fwant) < (K_f > 0 ? 1e-6 : 1e-8));
        const auto q = s.darcy_flux();
        CHECK(std::abs(q[2 * 25] - U) < 1e-6 * U);
    }
}

TEST_CASE("pressure diffusion in a compressible liquid matches exp(-D kappa^2 t)") {
    const size_t n = 64;
    Parameters p = column(n);
    p.edges = {Edge::Periodic, Edge::Periodic, Edge::Wall, Edge::Wall};
    p.bulk_modulus = 5.0;
    const double eps = 0.5, phi = 0.5;
    const double k = p.permeability(eps), L = n * p.dx;
    const double D = p.bulk_modulus * k / (p.viscosity * phi); // m^2/s
    const double kappa = 2 * std::numbers::pi / L;
    p.dt = 1e-3 / (D * kappa * kappa);
    const long steps = 1000;
    Solver s(p);
    s.set_solid(std::vector<double>(n, eps), std::vector<double>(2 * n, 0.0));
    s.set_node_kind(std::vector<NodeKind>(n, NodeKind::PartiallySaturated));
    std::vector<double> p0(n);
    for (size_t i = 0; i < n; ++i)
        p0[i] = 100.0 * std::sin(kappa * (i + 0.5) * p.dx);
    s.initialise_pressure(p0);
    for (long k2 = 0; k2 < steps; ++k2)
        s.step();
    const auto dp = s.pressure_change();
    double amp = 0;
    for (size_t i = 0; i < n; ++i)
        amp += dp[i] * std::sin(kappa * (i + 0.5) * p.dx);
    amp *= 2.0 / n / 100.0;
    const double exact = std::exp(-D * kappa * kappa * s.time());
    const double lambda_h = 4 * std::pow(std::sin(0.5 * kappa * p.dx), 2) / (p.dx * p.dx);
    const double discrete = std::pow(1.0 / (1.0 + D * p.dt * lambda_h), steps);
    INFO("amplitude " << amp << ", analytical " << exact << ", discrete " << discrete);
    CHECK(std::abs(amp - discrete) < 1e-10);
    CHECK(std::abs(amp - exact) / exact < 2e-3); // space and time truncation, ~1.3e-3 predicted
}

TEST_CASE("a uniform pack moving through liquid held by walls: drag mu phi u_s / k per volume") {
    // Between two fixed wall nodes, eps uniform (the solid's volume balance is met: its fraction
    // does not change), the solid at V. The walls pass no liquid, so the liquid stays at rest,
    // u_f = 0: the relative flux is -phi V and grad p = mu phi V / k. Force on the solid per
    // volume -grad p = -mu phi V / k: the interphase drag -mu phi^2 V / k plus the buoyancy of the
    // pressure ramp -(1 - phi) mu phi V / k.
    const size_t n = 40;
    Parameters p = column(n);
    const double eps = 0.6, phi = 1 - eps, V = 3e-5;
    Solver s(p);
    std::vector<NodeKind> kinds(n, NodeKind::PartiallySaturated);
    kinds.front() = kinds.back() = NodeKind::FixedWall;
    std::vector<double> e(n, eps), us(2 * n, 0.0);
    for (size_t i = 1; i + 1 < n; ++i)
        us[2 * i] = V;
    s.set_node_kind(kinds);
    s.set_solid(e, us);
    s.step();
    s.step(); // the second step sees the solid fraction unchanged
    const double k = p.permeability(eps);
    const auto f = s.hydro_force();
    const auto u = s.velocity();
    const auto q = s.darcy_flux();
    const double f_node = -p.viscosity * phi * V / k * p.dx * p.dx * p.thickness;
    double f_pack = 0;
    for (size_t i = 1; i + 1 < n; ++i) {
        CHECK(f[2 * i] == Approx(f_node).epsilon(1e-8));
        CHECK(std::abs(u[2 * i]) < 1e-8 * V);
        CHECK(q[2 * i] == Approx(-phi * V).epsilon(1e-8));
        f_pack += f[2 * i];
    }
    // the walls take the rest: the liquid's forces sum to zero
    CHECK(std::abs(f_pack + f[0] + f[2 * (n - 1)]) < 1e-12 * std::abs(f_pack));
    CHECK(f[2 * (n - 1)] > 0); // the pressure builds ahead of the pack, on the east wall
}

namespace {
// A 30-node column, arithmetic faces as mush-darcy runs: node 0 a wall of `wall` kind moving at
// `wall_u` along x, node 1 of solid fraction `eps1` whose solid moves at `u1`, a pack of 0.4 at
// rest beyond, open to the east. Two steps (the second sees the solid fraction unchanged).
struct WallColumn {
    Parameters p;
    std::vector<double> dp, force;
};
WallColumn wall_column(NodeKind wall, double wall_u, double eps1, double u1) {
    const size_t n = 30;
    WallColumn c{column(n), {}, {}};
    c.p.face_mean = mush::darcy::FaceMean::Arithmetic;
    c.p.edges = {Edge::Wall, Edge::Outflow, Edge::Wall, Edge::Wall};
    Solver s(c.p);
    std::vector<NodeKind> kinds(n, NodeKind::PartiallySaturated);
    kinds[0] = wall;
    std::vector<double> e(n, 0.4), us(2 * n, 0.0);
    e[0] = 0;
    e[1] = eps1;
    us[0] = wall_u;
    us[2] = u1;
    s.set_node_kind(kinds);
    s.set_solid(e, us);
    s.step();
    s.step();
    c.dp = s.pressure_change();
    const auto f = s.hydro_force();
    c.force.assign(f.begin(), f.end());
    return c;
}
} // namespace

TEST_CASE("a moving wall pushing a grain that fills the node beside it: no face-pressure spike") {
    // The push plate and, in front of it, a node the solid fills, carried along at the plate's
    // speed; the liquid it pushes leaves through the pack. The liquid at the wall moves with
    // it, so the relative flux through that node's half cell is phi (u_w - u_s) = 0 and the
    // plate feels the node's own pressure. (Taken as u_w - phi u_s, the face pressure was
    // p - 1.65e4 Pa: k(0.99) = 6e-17 m^2.)
    const double V = 3e-5;
    const WallColumn c = wall_column(NodeKind::MovingWall, V, 1.0, V);
    CHECK(std::abs(c.dp[1]) < 10.0); // Pa: the pushed liquid crossing 1.1 mm of pack, ~0.7 Pa
    CHECK(c.force[0] == Approx(-c.dp[1] * c.p.dx * c.p.thickness).epsilon(1e-12));
}

TEST_CASE(
    "a filled node moving towards a fixed wall: its face pressure follows its liquid's path") {
    // Arithmetic faces: the liquid of a node the solid fills leaves through the pore beside it,
    // and reaches the wall face the same way, so the half cell's pressure drop for its relative
    // flux -phi u_s takes that path's permeability. Through the node's own k(0.99) = 6e-17 m^2
    // the face pressure was 84 Pa above the node's. Liquid fraction 0.005 (k clamped at 0.99).
    const double V = 3e-5;
    const WallColumn c = wall_column(NodeKind::FixedWall, 0.0, 0.995, -V);
    const Parameters& p = c.p;
    const double path_k = 0.5 * (p.permeability(0.995) + p.permeability(0.4));
    const double drop = 0.5 * p.dx * p.viscosity * 0.005 * V / path_k; // Pa, 1.3e-4
    CHECK(c.force[0] == Approx(-(c.dp[1] + drop) * p.dx * p.thickness).epsilon(1e-9));
    CHECK(std::abs(c.force[0]) < 1e-3 * p.dx * p.thickness); // under 1 mPa on the face
}

TEST_CASE("solid entering a node drives its liquid out: volume balance of the liquid") {
    // Incompressible liquid in a closed box but for an open east edge; the solid fraction of one
    // node grows by d_eps in one step: the liquid leaving through the open edge is d_eps dx^2/dt.
    const size_t n = 30;
    Parameters p = column(n);
    p.edges = {Edge::Wall, Edge::Outflow, Edge::Wall, Edge::Wall};
    Solver s(p);
    std::vector<double> e(n, 0.3), us(2 * n, 0.0);
    s.set_node_kind(std::vector<NodeKind>(n, NodeKind::PartiallySaturated));
    s.set_solid(e, us);
    s.step();
    e[7] += 0.2;
    s.set_solid(e, us);
    s.step();
    const auto q = s.darcy_flux();
    const double want = 0.2 * p.dx / p.dt; // flux per unit width, m/s, out through every face east
    CHECK(q[2 * 20] == Approx(want).epsilon(1e-8));
    CHECK(std::abs(q[2 * 3]) < 1e-8 * want); // nothing flows west of the node
}

TEST_CASE("a solid zone that retreats and advances: the liquid keeps its mass (node conversion)") {
    // A closed box of pure liquid at the lattice bulk modulus; the solid zone holds the east
    // columns. It retreats by two columns (the sample dilates) and comes back. With
    // conserve-mass the liquid's volume at rho0, sum phi dx^2 (1 + p / K_f), stays that of the
    // start, so the mean pressure is K_f (N0 / N1 - 1); with neighbour-density the new nodes
    // bring liquid and the pressure stays 0.
    const size_t nx = 20, ny = 8, n = nx * ny;
    for (const bool conserve : {true, false}) {
        Parameters p = column(nx, ny);
        p.bulk_modulus = 3.35;
        p.liquid_permeability = 1e-9;
        p.conserve_mass_on_conversion = conserve;
        Solver s(p);
        auto kinds_with_zone_from = [&](size_t x0) {
            std::vector<NodeKind> k(n, NodeKind::Liquid);
            for (size_t m = 0; m < n; ++m)
                if (m % nx >= x0)
                    k[m] = NodeKind::SolidZone;
            return k;
        };
        const std::vector<double> eps(n, 0.0), us(2 * n, 0.0);
        auto liquid_volume = [&](size_t x0) {
            const auto dp = s.pressure_change();
            double v = 0;
            for (size_t m = 0; m < n; ++m)
                if (m % nx < x0)
                    v += 1.0 + dp[m] / p.bulk_modulus;
            return v; // in nodes' worth of liquid at rho0
        };
        s.set_node_kind(kinds_with_zone_from(14));
        s.set_solid(eps, us);
        s.step();
        s.step();
        const double n0 = 14.0 * ny;
        REQUIRE(liquid_volume(14) == Approx(n0).epsilon(1e-12));
        s.set_node_kind(kinds_with_zone_from(16)); // retreats: the liquid has 16 columns to fill
        s.set_solid(eps, us);
        for (int k = 0; k < 20; ++k)
            s.step();
        const auto dp = s.pressure_change();
        double mean = 0;
        for (size_t m = 0; m < n; ++m)
            mean += m % nx < 16 ? dp[m] / (16.0 * ny) : 0.0;
        if (conserve) {
            CHECK(liquid_volume(16) == Approx(n0).epsilon(1e-12));
            CHECK(mean == Approx(p.bulk_modulus * (14.0 / 16.0 - 1.0)).epsilon(1e-9));
        } else {
            CHECK(std::abs(mean) < 1e-12);
        }
        s.set_node_kind(kinds_with_zone_from(14)); // and back
        s.set_solid(eps, us);
        for (int k = 0; k < 20; ++k)
            s.step();
        if (conserve)
            CHECK(liquid_volume(14) == Approx(n0).epsilon(1e-12));
    }
}

TEST_CASE("a disk translating through a closed box: the liquid keeps its mass") {
    // A disk of radius 6 dx (its solid fraction sampled on 16 x 16 points per node) crosses 5
    // spacings of a closed box of liquid at the lattice bulk modulus. At this K_f the pressure
    // at the disk's faces is of order K_f itself, so the liquid a node holds,
    // phi dx^2 (1 + p / K_f), must be balanced with the phi of each end of the step: with phi_new
    // on both sides the box lost 0.57% of its liquid over these 5 spacings (1.3% over 10) and the
    // mean pressure fell without bound.
    const size_t nx = 60, ny = 60, n = nx * ny;
    Parameters p = column(nx, ny);
    p.bulk_modulus = p.rho0 * p.dx * p.dx / (3 * p.dt * p.dt); // the LBM's, 3.35 Pa
    p.liquid_permeability = p.dx * p.dx / 12;
    p.face_mean = mush::darcy::FaceMean::Arithmetic;
    // the discretisation's balance, not the solver's: at the default 1e-8 the CG residual
    // itself adds 1.3e-9 of the liquid over these 1000 steps
    p.cg_tolerance = 1e-12;
    const double V = 3e-4, r = 6 * p.dx, phi_min = 1 - p.permeability.max_solid_fraction;
    Solver s(p);
    std::vector<double> eps(n), us(2 * n);
    std::vector<NodeKind> kind(n);
    auto place = [&](int k) {
        const double x0 = 20 * p.dx + V * k * p.dt, y0 = 30.3 * p.dx;
        for (size_t m = 0; m < n; ++m) {
            const size_t x = m % nx, y = m / nx;
            eps[m] = us[2 * m] = us[2 * m + 1] = 0;
            kind[m] = NodeKind::Liquid;
            if (x == 0 || y == 0 || x == nx - 1 || y == ny - 1) {
                kind[m] = NodeKind::FixedWall;
                continue;
            }
            int in = 0;
            for (int j = 0; j < 16; ++j)
                for (int i = 0; i < 16; ++i) {
                    const double px = (x + (i + 0.5) / 16) * p.dx - x0,
                                 py = (y + (j + 0.5) / 16) * p.dx - y0;
                    in += px * px + py * py <= r * r;
                }
            if (in) {
                eps[m] = in / 256.0;
                us[2 * m] = V;
                kind[m] = NodeKind::PartiallySaturated;
            }
        }
        s.set_node_kind(kind);
        s.set_solid(eps, us);
    };
    auto liquid = [&] { // nodes' worth of liquid at rho0, and the mean pressure of pure liquid
        const auto dp = s.pressure_change();
        double v = 0, pure = 0;
        int count = 0;
        for (size_t m = 0; m < n; ++m) {
            if (kind[m] == NodeKind::FixedWall)
                continue;
            v += std::max(1 - eps[m], phi_min) * (1 + dp[m] / p.bulk_modulus);
            if (eps[m] == 0) {
                pure += dp[m];
                ++count;
            }
        }
        return std::pair{v, pure / count};
    };
    place(0);
    s.step();
    const double v0 = liquid().first;
    for (int k = 1; k <= 1000; ++k) {
        place(k);
        s.step();
    }
    const auto [v1, pure_mean] = liquid();
    CHECK(std::abs(v1 - v0) < 1e-9 * v0); // of 3250 nodes' worth
    CHECK(std::abs(pure_mean) < 1e-3 * p.bulk_modulus);
}

TEST_CASE("the liquid's forces sum to zero in a periodic box with walls, zones and clusters") {
    const size_t nx = 48, ny = 40, n = nx * ny;
    for (double kl : {0.0, 1e-7}) {
        for (double K_f : {0.0, 3.4}) {
            Parameters p = column(nx, ny);
            p.edges = {Edge::Periodic, Edge::Periodic, Edge::Periodic, Edge::Periodic};
            p.bulk_modulus = K_f;
            p.liquid_permeability = kl;
            Solver s(p);
            std::mt19937 rng(3);
            std::uniform_real_distribution<double> U(0, 1);
            std::vector<double> e(n), us(2 * n);
            std::vector<NodeKind> kinds(n, NodeKind::Liquid);
            for (size_t m = 0; m < n; ++m) {
                const double r = U(rng);
                e[m] = r < 0.3 ? 0.0 : (r < 0.4 ? 1.0 : U(rng));
                us[2 * m] = 1e-4 * (U(rng) - 0.5);
                us[2 * m + 1] = 1e-4 * (U(rng) - 0.5);
                if (e[m] > 0)
                    kinds[m] = NodeKind::PartiallySaturated;
            }
            for (size_t x = 5; x < 30; ++x) { // a moving plate and a solid zone
                kinds[10 * nx + x] = NodeKind::MovingWall;
                us[2 * (10 * nx + x) + 1] = 2e-5;
                kinds[30 * nx + x] = NodeKind::SolidZone;
            }
            s.set_node_kind(kinds);
            s.set_solid(e, us);
            for (int k = 0; k < 3; ++k)
                s.step();
            s.check_health();
            const auto tot = s.total_hydro_force();
            const auto lost = s.force_on_pure_liquid();
            double scale = 0;
            for (double v : s.hydro_force())
                scale += std::abs(v);
            INFO("liquid permeability " << kl << " bulk modulus " << K_f);
            REQUIRE(scale > 0);
            CHECK(std::abs(tot[0] + lost[0]) < 1e-12 * scale);
            CHECK(std::abs(tot[1] + lost[1]) < 1e-12 * scale);
            if (kl == 0) { // no resistance in pure liquid: nothing is lost there
                CHECK(lost[0] == 0);
                CHECK(lost[1] == 0);
            }
        }
    }
}

TEST_CASE("pure liquid of a large finite permeability tends to the Stokes-free limit") {
    // A slab of solid moving in a channel with liquid on both sides: with infinite liquid
    // permeability (one pressure per liquid region) and with a large finite one.
    const size_t nx = 60, ny = 8, n = nx * ny;
    auto drag = [&](double kl) {
        Parameters p = column(nx, ny);
        p.liquid_permeability = kl;
        Solver s(p);
        std::vector<double> e(n, 0.0), us(2 * n, 0.0);
        std::vector<NodeKind> kinds(n, NodeKind::Liquid);
        for (size_t y = 0; y < ny; ++y)
            for (size_t x = 25; x < 35; ++x) {
                e[y * nx + x] = 0.5;
                us[2 * (y * nx + x)] = 1e-5;
                kinds[y * nx + x] = NodeKind::PartiallySaturated;
            }
        s.set_node_kind(kinds);
        s.set_solid(e, us);
        s.step();
        return s.total_hydro_force()[0] + s.force_on_pure_liquid()[0];
    };
    const double f_inf = drag(0);
    const double f_big = drag(1e-3);
    INFO("infinite " << f_inf << " finite " << f_big);
    CHECK(f_inf < 0);
    CHECK(std::abs(f_big - f_inf) < 1e-4 * std::abs(f_inf));
}

TEST_CASE("permeability: Kozeny-Carman and a table of the LBM's own permeability runs") {
    const double d = 100e-6;
    auto kc = Permeability::kozeny_carman(d, 180);
    CHECK(kc(0.5) == Approx(d * d * 0.125 / (180 * 0.25)).epsilon(1e-14));
    CHECK(kc(1.0) == Approx(kc(0.99)).epsilon(1e-14)); // clamped
    auto t = Permeability::table(
        std::string(MUSH_DARCY_DATA_DIR) + "/lbm_permeability_square_array.dat", d);
    // at its rows it gives k = L^2 / K, K the LBM's F/(mu U), with L^2 = pi a^2 / eps
    const double a = d / 2;
    CHECK(t(0.3) == Approx(std::numbers::pi * a * a / 0.3 / 101.589).epsilon(1e-5));
    CHECK(t(0.5) == Approx(std::numbers::pi * a * a / 0.5 / 518.49).epsilon(1e-5));
    // monotone between rows and beyond them
    double prev = t(0.0);
    for (double e = 0.01; e < 0.995; e += 0.01) {
        CHECK(t(e) < prev);
        prev = t(e);
    }
    CHECK_THROWS_AS(Permeability::table({0.2, 0.1}, {1, 2}, d), mush::InputError);
}

TEST_CASE("restart from a checkpoint continues bit for bit") {
    const size_t nx = 30, ny = 20, n = nx * ny;
    Parameters p = column(nx, ny);
    p.bulk_modulus = 3.4;
    std::vector<double> e(n, 0.0), us(2 * n, 0.0);
    std::vector<NodeKind> kinds(n, NodeKind::Liquid);
    for (size_t m = 0; m < n; ++m)
        if ((m % nx) > 10 && (m % nx) < 20) {
            e[m] = 0.3 + 0.01 * double(m % 7);
            us[2 * m] = 1e-5;
            kinds[m] = NodeKind::PartiallySaturated;
        }
    for (size_t x = 0; x < nx; ++x)
        kinds[(ny - 1) * nx + x] = NodeKind::MovingWall, us[2 * ((ny - 1) * nx + x) + 1] = -1e-5;
    Solver a(p), b(p);
    for (Solver* s : {&a, &b}) {
        s->set_node_kind(kinds);
        s->set_solid(e, us);
    }
    for (int k = 0; k < 5; ++k)
        a.step();
    const std::string file = (std::filesystem::temp_directory_path() /
                              ("darcy-ckpt-" + std::to_string(getpid()) + ".h5"))
                                 .string();
    a.write_checkpoint(file);
    b.read_checkpoint(file);
    std::filesystem::remove(file);
    for (int k = 0; k < 5; ++k) {
        a.step();
        b.step();
    }
    CHECK(a.pressure_change() == b.pressure_change());
    CHECK(a.hydro_force() == b.hydro_force());
    CHECK(a.time() == b.time());
}

// bench_darcy: wall time per coupling step of mush::darcy::Solver against mush::lbm::Solver on
// the same lattice, the same moving grains (disks of 3.25 dx diameter seen at 0.8 of their size,
// as sample C at the paper's 40 um spacing) inside a solid zone frame, with a push plate; the
// ratio is measured in the same run. A plain timed executable:
//   bench_darcy [nx ny steps [mode...]]   modes: auto direct cg (default: auto direct cg)
// default: the demo lattice 68 x 86 (400 steps), the case C lattice at scale 1 (260 x 300, 100
// steps) and 500 x 400 (20 steps). Prints ms per step of each, darcy/lbm, and the solver's
// work: mean CG iterations and the number of factorisations over the timed steps; then mush-darcy
// auto at 10 x the step (as paper.C_darcy couples it) per simulated second. Exits 1 when that is
// slower than mush-lbm on any lattice (per coupling step mush-darcy is slower: docs/darcy.md).
#include "darcy/solver.hpp"
#include "lbm/solver.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <random>
#include <string>
#include <type_traits>
#include <vector>

using mush::exchange::NodeKind;

namespace {

struct Scene {
    size_t nx, ny;
    std::vector<NodeKind> kind;
    std::vector<double> eps, us;
};

// Disks on a jittered square grid (solid fraction about 0.45 as seen by the liquid), moving
// slowly, inside a two-node solid-zone frame, a plate of moving-wall nodes along the north side.
Scene scene(size_t nx, size_t ny, double dx, double t) {
    Scene s{nx, ny, std::vector<NodeKind>(nx * ny, NodeKind::Liquid),
            std::vector<double>(nx * ny, 0), std::vector<double>(2 * nx * ny, 0)};
    const double d = 3.25 * dx, r = 0.4 * d, pitch = 1.05 * d;
    std::mt19937 rng(11);
    std::uniform_real_distribution<double> U(-0.05, 0.05);
    for (double cy = 2 * dx + pitch / 2; cy < (ny - 3) * dx; cy += pitch)
        for (double cx = 2 * dx + pitch / 2; cx < (nx - 2) * dx; cx += pitch) {
            const double vx = 1e-5 * U(rng) * 20, vy = -3e-5 * (cy / (ny * dx));
            const double x0 = cx + U(rng) * d + vx * t, y0 = cy + U(rng) * d + vy * t;
            const long lo_x = std::max(0L, long((x0 - r) / dx) - 1),
                       hi_x = std::min(long(nx) - 1, long((x0 + r) / dx) + 1);
            const long lo_y = std::max(0L, long((y0 - r) / dx) - 1),
                       hi_y = std::min(long(ny) - 1, long((y0 + r) / dx) + 1);
            for (long y = lo_y; y <= hi_y; ++y)
                for (long x = lo_x; x <= hi_x; ++x) {
                    int in = 0;
                    for (int j = 0; j < 8; ++j)
                        for (int i = 0; i < 8; ++i) {
                            const double px = (x + (i + 0.5) / 8) * dx - x0,
                                         py = (y + (j + 0.5) / 8) * dx - y0;
                            in += px * px + py * py <= r * r;
                        }
                    const size_t m = size_t(y) * nx + size_t(x);
                    if (in) {
                        s.eps[m] = std::min(1.0, s.eps[m] + in / 64.0);
                        s.us[2 * m] = vx;
                        s.us[2 * m + 1] = vy;
                    }
                }
        }
    for (size_t y = 0; y < ny; ++y)
        for (size_t x = 0; x < nx; ++x) {
            const size_t m = y * nx + x;
            if (x < 2 || x >= nx - 2 || y < 2) {
                s.kind[m] = NodeKind::SolidZone;
                s.eps[m] = 0;
                s.us[2 * m] = s.us[2 * m + 1] = 0;
            } else if (y >= ny - 3) {
                s.kind[m] = NodeKind::MovingWall;
                s.eps[m] = 0;
                s.us[2 * m] = 0;
                s.us[2 * m + 1] = -3e-5;
            } else if (s.eps[m] > 0) {
                s.kind[m] = NodeKind::PartiallySaturated;
            }
        }
    return s;
}

struct Timing {
    double seconds_per_step = 0;
    double mean_iterations = 0;
    int factorisations = 0;
    std::string method;
};

// The geometry is rebuilt every step, as the coupler sends it; its cost is not timed. One
// untimed step first (allocation, pattern, first factorisation), as a coupled run amortises them.
template <class S>
Timing time_steps(S& solver, size_t nx, size_t ny, double dx, double dt, int steps) {
    Timing r;
    double total = 0;
    for (int k = 0; k <= steps; ++k) {
        Scene sc = scene(nx, ny, dx, k * dt);
        const auto t0 = std::chrono::steady_clock::now();
        solver.set_node_kind(sc.kind);
        solver.set_solid(sc.eps, sc.us);
        solver.step();
        const double t =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        if (k == 0)
            continue;
        total += t;
        if constexpr (std::is_same_v<S, mush::darcy::Solver>) {
            r.mean_iterations += solver.last_solve().iterations;
            r.factorisations += solver.last_solve().factorised;
            r.method = solver.last_solve().method;
        }
    }
    r.seconds_per_step = total / steps;
    r.mean_iterations /= steps;
    return r;
}

struct Ratios {
    double per_step = 0;           // darcy auto / lbm, one coupling step each
    double per_simulated_time = 0; // darcy auto at 10 x the step / lbm, per second simulated
};

// Returns the largest darcy auto / lbm ratios seen.
Ratios compare(size_t nx, size_t ny, int steps, const std::vector<std::string>& modes) {
    const double dx = 40e-6, dt = 6.66e-4;
    mush::lbm::SolverParameters lp;
    lp.nx = nx;
    lp.ny = ny;
    lp.dx = dx;
    lp.dt = dt;
    lp.rho0 = 2787;
    lp.viscosity = 1.7e-3;
    lp.thickness = 180e-6;
    lp.warn = [](const std::string&) {};
    mush::lbm::Solver lbm(lp);
    mush::darcy::Parameters dp;
    dp.nx = nx;
    dp.ny = ny;
    dp.dx = dx;
    dp.dt = dt;
    dp.rho0 = 2787;
    dp.viscosity = 1.7e-3;
    dp.thickness = 180e-6;
    dp.bulk_modulus = dp.rho0 * dx * dx / (3 * dt * dt); // the LBM's, as mush-darcy's default
    dp.liquid_permeability = dx * dx / 12;
    dp.face_mean = mush::darcy::FaceMean::Arithmetic; // mush-darcy's default
    if (const char* t = std::getenv("BENCH_DARCY_TOL"))
        dp.cg_tolerance = std::atof(t);
    const Timing t_lbm = time_steps(lbm, nx, ny, dx, dt, steps);
    Ratios worst;
    for (const std::string& name : modes) {
        dp.linear_solver = mush::darcy::parse_linear_solver(name);
        mush::darcy::Solver darcy(dp);
        const Timing t = time_steps(darcy, nx, ny, dx, dt, steps);
        const double ratio = t.seconds_per_step / t_lbm.seconds_per_step;
        if (name == "auto")
            worst.per_step = std::max(worst.per_step, ratio);
        std::printf(
            "%5zu x %-5zu %5d steps  mush-lbm %9.3f ms/step  mush-darcy %-6s %9.3f ms/step  "
            "darcy/lbm = %-6.3g (%s, %zu unknowns, %.1f CG iterations/step, %d "
            "factorisations)\n",
            nx, ny, steps, 1e3 * t_lbm.seconds_per_step, name.c_str(), 1e3 * t.seconds_per_step,
            ratio, t.method.c_str(), darcy.unknowns(), t.mean_iterations, t.factorisations);
    }
    // The Darcy liquid has no sound to resolve and its storage term is implicit: coupled at 10 x
    // the LBM's step (K_f held at the LBM lattice's) case C gives the same run (paper.C_darcy,
    // docs/darcy.md). Same solid motion per simulated second, a tenth of the steps.
    dp.linear_solver = mush::darcy::parse_linear_solver("auto");
    dp.dt = 10 * dt;
    mush::darcy::Solver darcy10(dp);
    const int steps10 = std::max(1, steps / 10);
    const Timing t10 = time_steps(darcy10, nx, ny, dx, dp.dt, steps10);
    const double per_lbm_step = t10.seconds_per_step / 10;
    const double ratio10 = per_lbm_step / t_lbm.seconds_per_step;
    worst.per_simulated_time = std::max(worst.per_simulated_time, ratio10);
    std::printf("%5zu x %-5zu %5d steps  mush-darcy auto at 10 x dt: %9.3f ms/step = %9.3f ms per "
                "LBM step of simulated time, darcy/lbm = %-6.3g (%.1f CG iterations/step)\n",
                nx, ny, steps10, 1e3 * t10.seconds_per_step, 1e3 * per_lbm_step, ratio10,
                t10.mean_iterations);
    return worst;
}

} // namespace

int main(int argc, char** argv) {
    std::printf("wall time per coupling step, same lattice, same moving solid (one LBM step = one "
                "coupling step), OMP_NUM_THREADS threads\n");
    Ratios worst;
    auto keep = [&](const Ratios& r) {
        worst.per_step = std::max(worst.per_step, r.per_step);
        worst.per_simulated_time = std::max(worst.per_simulated_time, r.per_simulated_time);
    };
    if (argc >= 4) {
        std::vector<std::string> modes;
        for (int i = 4; i < argc; ++i)
            modes.emplace_back(argv[i]);
        if (modes.empty())
            modes = {"auto", "direct", "cg"};
        keep(compare(std::strtoul(argv[1], nullptr, 10), std::strtoul(argv[2], nullptr, 10),
                     std::atoi(argv[3]), modes));
    } else {
        keep(compare(68, 86, 400, {"auto", "direct", "cg"}));
        keep(compare(260, 300, 100, {"auto", "cg"}));
        keep(compare(500, 400, 20, {"auto", "cg"}));
    }
    std::printf("worst darcy/lbm: %.3g per coupling step, %.3g per simulated second at 10 x the "
                "step\n",
                worst.per_step, worst.per_simulated_time);
    if (worst.per_simulated_time > 1.0) {
        std::printf("FAIL: mush-darcy (auto) at 10 x the step is %.3g times slower than mush-lbm "
                    "per simulated second\n",
                    worst.per_simulated_time);
        return 1;
    }
    return 0;
}

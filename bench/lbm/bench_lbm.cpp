// bench_lbm: lattice updates per second of the fused PSM stream-and-collide step against the
// memory bandwidth the same machine reaches in the same run (STREAM triad a = b + s c).
//
//   bench_lbm [nx=1000] [steps=60] [--json FILE]
//
// The kernel must at least read and write the nine populations and read the PSM weight and solid
// velocity and write the solid force at every node: 9*8 + 9*8 + 8 + 16 + 16 = 184 bytes per node
// update (write-allocate traffic not counted, as STREAM does not count it). The roofline is
// triad bandwidth / 184 B; the goal is 80% of it, the floor 50%, for the forced loop (a body
// force on every node). The unforced loop, which coupled runs take unless gravity acts on the
// liquid or a Hele-Shaw gap is set, is reported beside it.
#include "common/run_directory.hpp"
#include "lbm/solver.hpp"

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <nlohmann/json.hpp>
#include <omp.h>
#include <random>
#include <string>
#include <vector>

namespace {

// Best-of-`repeats` triad bandwidth in bytes/s over arrays of n doubles (24 bytes per element).
double triad_bandwidth(size_t n, int repeats) {
    std::vector<double> a(n), b(n), c(n);
#pragma omp parallel for schedule(static)
    for (long i = 0; i < static_cast<long>(n); ++i) {
        a[i] = 0.0;
        b[i] = 1.0 + 1e-9 * i;
        c[i] = 2.0 - 1e-9 * i;
    }
    const double s = 0.5;
    double best = 1e300;
    for (int r = 0; r < repeats; ++r) {
        const double t0 = mush::wall_seconds();
#pragma omp parallel for schedule(static)
        for (long i = 0; i < static_cast<long>(n); ++i)
            a[i] = b[i] + s * c[i];
        best = std::min(best, mush::wall_seconds() - t0);
    }
    volatile double sink = a[n / 2];
    (void)sink;
    return 24.0 * static_cast<double>(n) / best;
}

} // namespace

int main(int argc, char** argv) {
    size_t nx = 1000;
    long steps = 60;
    std::string json_path;
    std::vector<std::string> positional;
    for (int i = 1; i < argc; ++i) {
        const std::string a = argv[i];
        if (a == "--json" && i + 1 < argc)
            json_path = argv[++i];
        else
            positional.push_back(a);
    }
    if (positional.size() > 0)
        nx = std::stoul(positional[0]);
    if (positional.size() > 1)
        steps = std::stol(positional[1]);

    const int threads = omp_get_max_threads();
    using namespace mush::lbm;
    // Every node partially saturated: a random solid fraction in (0, 0.9], grains at rest.
    std::mt19937_64 rng(42);
    std::uniform_real_distribution<double> u(1e-3, 0.9);
    std::vector<double> eps(nx * nx), us(2 * nx * nx, 0.0);
    for (double& e : eps)
        e = u(rng);
    // Best seconds per step of the fused PSM sweep, with a body force (the forced loop: one
    // more equilibrium per node, the floor's case) or without (the loop coupled runs take).
    const auto seconds_per_step = [&](double body_acceleration) {
        SolverParameters p; // the paper's liquid (Table 4, B), 40 um lattice
        p.nx = p.ny = nx;
        p.edges = {Edge::Periodic, Edge::Periodic, Edge::Periodic, Edge::Periodic};
        p.body_acceleration = {body_acceleration, 0.0};
        p.warn = [](const std::string&) {};
        Solver s(p);
        s.set_solid(eps, us);
        s.run(5); // warm caches and pages
        double best = 1e300;
        for (int rep = 0; rep < 3; ++rep) {
            const double t0 = mush::wall_seconds();
            s.run(steps / 3);
            best = std::min(best, (mush::wall_seconds() - t0) / double(steps / 3));
        }
        s.check_health();
        return best;
    };

    // Interleave: triad, kernels, triad — the machine is shared, so take the best of each.
    const size_t triad_n = 1u << 24; // 3 x 128 MiB, far beyond any cache
    double bw = triad_bandwidth(triad_n, 5);
    const double best_step = seconds_per_step(1e-2);
    const double best_step_unforced = seconds_per_step(0.0);
    bw = std::max(bw, triad_bandwidth(triad_n, 5));

    const double nodes = double(nx) * double(nx);
    const double mlups = nodes / best_step / 1e6;
    const double mlups_unforced = nodes / best_step_unforced / 1e6;
    const double bytes_per_update = 184.0;
    const double bytes_with_write_allocate = 184.0 + 9 * 8 + 2 * 8;
    const double roofline_mlups = bw / bytes_per_update / 1e6;
    const double fraction = mlups / roofline_mlups;

    std::printf("bench_lbm: %zu x %zu partially saturated nodes, TRT, %d threads\n", nx, nx,
                threads);
    std::printf("  kernel            %8.1f MLUPS (best of 3 x %ld steps; with a body force)\n",
                mlups, steps / 3);
    std::printf("  triad bandwidth   %8.2f GB/s (same run, best of 10)\n", bw / 1e9);
    std::printf("  bytes per update  %8.0f (minimum; %0.f with write-allocate)\n",
                bytes_per_update, bytes_with_write_allocate);
    std::printf("  roofline          %8.1f MLUPS -> reached %.1f%% (floor 50%%, goal 80%%)\n",
                roofline_mlups, 100 * fraction);
    std::printf("  kernel traffic    %8.2f GB/s\n", mlups * 1e6 * bytes_per_update / 1e9);
    std::printf("  unforced kernel   %8.1f MLUPS -> %.1f%% of the roofline (no body force, one "
                "equilibrium fewer per node: most coupled runs' loop)\n",
                mlups_unforced, 100 * mlups_unforced / roofline_mlups);
    nlohmann::json j = {{"nx", nx},
                        {"threads", threads},
                        {"mlups", mlups},
                        {"triad_bandwidth_GB_s", bw / 1e9},
                        {"bytes_per_node_update", bytes_per_update},
                        {"bytes_per_node_update_with_write_allocate", bytes_with_write_allocate},
                        {"roofline_mlups", roofline_mlups},
                        {"roofline_fraction", fraction},
                        {"mlups_unforced", mlups_unforced},
                        {"roofline_fraction_unforced", mlups_unforced / roofline_mlups},
                        {"floor", 0.5},
                        {"goal", 0.8}};
    if (!json_path.empty())
        mush::write_file_atomic(json_path, j.dump(2) + "\n");
    return fraction >= 0.5 ? 0 : 1;
}

// bench_mapping: the coupler's own work per coupling step, alone, on a recorded paper-size step.
// Reads a dem_state and an lbm_output kept by `mush-couple --record DIR` and times
// Mapping::to_lattice and Mapping::to_bodies (median of repeated calls) on the lattice given, so
// the mapping's share of a coupled step (bench/coupled/run.sh) can be taken apart from the
// solvers and the exchange. With OpenMP the thread count is OMP_NUM_THREADS.
//   bench_mapping RECORD_DIR NX NY DX_m ORIGIN_X_m ORIGIN_Y_m [REPEATS]
#include "exchange/schema.hpp"
#include "mapping.hpp"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#ifdef _OPENMP
#include <omp.h>
#endif

using namespace mush;

namespace {
exchange::Message load(const std::filesystem::path& file, const exchange::MessageSpec& spec) {
    std::ifstream in(file, std::ios::binary);
    if (!in) {
        std::fprintf(stderr, "bench_mapping: cannot read '%s'\n", file.c_str());
        std::exit(2);
    }
    std::vector<char> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    return exchange::Message::decode(spec, reinterpret_cast<const std::byte*>(bytes.data()),
                                     bytes.size());
}

std::filesystem::path first_with(const std::filesystem::path& dir, const std::string& suffix) {
    std::vector<std::filesystem::path> found;
    for (const auto& e : std::filesystem::directory_iterator(dir)) {
        const std::string name = e.path().filename().string();
        if (name.size() > suffix.size() &&
            name.compare(name.size() - suffix.size(), suffix.size(), suffix) == 0 &&
            name.rfind("000000_", 0) != 0)
            found.push_back(e.path());
    }
    if (found.empty()) {
        std::fprintf(stderr, "bench_mapping: no *%s after step 0 in '%s'\n", suffix.c_str(),
                     dir.c_str());
        std::exit(2);
    }
    std::sort(found.begin(), found.end());
    return found.front();
}

double seconds() {
    return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch())
        .count();
}

double median(std::vector<double> v) {
    std::sort(v.begin(), v.end());
    return v[v.size() / 2];
}
} // namespace

int main(int argc, char** argv) {
    if (argc < 7) {
        std::fprintf(stderr,
                     "usage: bench_mapping RECORD_DIR NX NY DX_m ORIGIN_X_m ORIGIN_Y_m [REPEATS]\n");
        return 2;
    }
    const std::filesystem::path dir = argv[1];
    coupler::LatticeGeometry g;
    g.nx = std::stoul(argv[2]);
    g.ny = std::stoul(argv[3]);
    g.dx = std::stod(argv[4]);
    g.origin_x = std::stod(argv[5]);
    g.origin_y = std::stod(argv[6]);
    const int repeats = argc > 7 ? std::stoi(argv[7]) : 50;

    exchange::Message state = load(first_with(dir, "_dem_state.h5"), exchange::dem_state());
    exchange::Message lbm_out = load(first_with(dir, "_lbm_output.h5"), exchange::lbm_output());
    exchange::Message lbm_in(exchange::lbm_input()), dem_in(exchange::dem_input());
    coupler::Mapping mapping(g, coupler::MappingOptions{});

    std::vector<double> t_lattice, t_bodies;
    for (int r = 0; r < repeats + 2; ++r) {
        double t0 = seconds();
        mapping.to_lattice(state, lbm_in);
        double t1 = seconds();
        mapping.to_bodies(lbm_out, dem_in);
        double t2 = seconds();
        if (r >= 2) { // the first calls size the scratch buffers
            t_lattice.push_back(t1 - t0);
            t_bodies.push_back(t2 - t1);
        }
    }
    int threads = 1;
#ifdef _OPENMP
    threads = omp_get_max_threads();
#endif
    const double a = median(t_lattice), b = median(t_bodies);
    std::printf("bench_mapping: %zu bodies, %zu circles, %zu nodes, %d thread(s)\n",
                state.dim("n_bodies"), state.i64("circles/body").size(), g.nodes(), threads);
    std::printf("  to_lattice %.3f ms  to_bodies %.3f ms  per coupling step %.3f ms (median of %d)\n",
                1e3 * a, 1e3 * b, 1e3 * (a + b), repeats);
    return 0;
}

// bench_dem_pack [steps] [out.json]: builds a dense pack of ~8000 two-circle grains (sample D's
// size distribution, isotropic compression to 500 N/m), switches to the shear-stage contact
// laws (Table 3) and times `steps` steps on 2 threads and on 1 thread. Prints particle-timesteps
// per second and the speed-up; reports whether LAMMPS is installed for the cross-code run.
#include "common/run_directory.hpp"
#include "generate/sample.hpp"

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <nlohmann/json.hpp>
#include <omp.h>

using namespace mush::dem;

int main(int argc, char** argv) {
    const long steps = argc > 1 ? std::atol(argv[1]) : 2000;
    SampleSpec spec; // sample D (Tables 1, 3)
    spec.width = spec.height = 10e-3;
    spec.mean_diameter = 120e-6;
    spec.min_diameter = 90e-6;
    spec.max_diameter = 160e-6;
    spec.density = 2625;
    spec.target_packing = 0.92;
    spec.scale = 0.98;
    spec.friction_generation = 0.1;
    spec.max_steps = 20000; // dense and jammed; full settling is not needed for timing
    spec.measurement_circles = 10;
    spec.shear.dt = 6.66e-6;
    spec.shear.contact.kn_plastic = 1e-7;
    GenerationReport rep;
    omp_set_num_threads(2);
    const double tg = mush::wall_seconds();
    Simulation sim = generate_sample(spec, rep);
    const double gen_s = mush::wall_seconds() - tg;
    // Shake the pack a little so contacts slide and the history code runs.
    for (auto& v : sim.mutable_bodies().velocity)
        v = {1e-4, -5e-5};
    nlohmann::json out;
    out["grains"] = rep.grains;
    out["circles"] = rep.circles;
    out["generation_s"] = gen_s;
    out["generation_steps"] = rep.steps;
    out["generation_particle_steps_per_s"] = double(rep.grains) * double(rep.steps) / gen_s;
    for (int threads : {2, 1}) {
        omp_set_num_threads(threads);
        Simulation s = sim;
        s.advance(50); // warm-up (neighbour list, caches)
        const int64_t rebuilds0 = s.neighbour_rebuilds();
        const double t0 = mush::wall_seconds();
        s.advance(steps);
        const double t = mush::wall_seconds() - t0;
        const double rate = double(rep.grains) * double(steps) / t;
        out["threads_" + std::to_string(threads)] = {{"seconds", t},
                                                     {"particle_steps_per_s", rate},
                                                     {"contacts", s.contacts().size()},
                                                     {"neighbour_rebuilds", s.neighbour_rebuilds() - rebuilds0},
                                                     {"steps", steps}};
    }
    out["speedup_2_over_1"] = out["threads_2"]["particle_steps_per_s"].get<double>() /
                              out["threads_1"]["particle_steps_per_s"].get<double>();
    const bool lammps = std::system("command -v lmp > /dev/null 2>&1 || command -v lmp_serial > "
                                    "/dev/null 2>&1") == 0;
    out["lammps"] = lammps ? "installed: cross-code run not automated yet"
                           : "not installed (Debian package lammps absent): no comparison";
    const std::string text = out.dump(2);
    std::printf("%s\n", text.c_str());
    if (argc > 2)
        std::ofstream(argv[2]) << text << "\n";
    return 0;
}

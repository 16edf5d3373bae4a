// bench_dem_pack [steps] [out.json] [repeats]: DEM speed in particle-timesteps per second, two
// packs, every timing from this one run (each code measured back to back on the same machine):
//
// 1. mush's own workload: a dense pack of ~8000 two-circle grains (sample D's size
//    distribution, isotropic compression to 500 N/m), shear-stage laws of Table 3 (Fig. 2a
//    elastic-plastic grain contacts, shear springs, rolling resistance, bonded membrane), timed
//    on 2 threads and on 1 thread.
// 2. The cross-code run: the same 15,690 circles (their radii) as a dense pack of disks in a box
//    of four fixed walls (make_disk_pack), the linear contact law (k_n,e, k_s = k_n,e / kappa,
//    mu; walls k_n,g-w), no rolling resistance, no damping, dt 6.66e-6 s, timed in mush on 2
//    threads and on 1 thread and, when built with LAMMPS (liblammps-dev), in LAMMPS with
//    gran/hooke/history on one rank from the same positions and velocities. The ratios
//    mush / LAMMPS are this like-for-like comparison; the state after the timed steps is
//    compared (kinetic energy, contacts, mean normal force, positions) to show it is the same
//    physical system.
// `repeats` (default 1): each timing is the fastest of that many runs of the same steps.
#include "common/run_directory.hpp"
#include "disk_pack.hpp"
#include "generate/sample.hpp"
#include "pack_figures.hpp"
#ifdef MUSH_BENCH_WITH_LAMMPS
#include "lammps_disk_run.hpp"
#endif

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <nlohmann/json.hpp>
#include <omp.h>

using namespace mush::dem;
using mush::bench::DiskState;

namespace {

struct Timed {
    double seconds = 1e300;
    int64_t rebuilds = 0;
    Simulation final_state{Parameters{}};
};

// The fastest of `repeats` runs of `steps` steps from `start` (after 50 warm-up steps).
Timed time_mush(const Simulation& start, int threads, long steps, int repeats) {
    omp_set_num_threads(threads);
    Timed best;
    for (int r = 0; r < repeats; ++r) {
        Simulation s = start;
        s.advance(50); // warm-up (neighbour list, caches)
        const int64_t rebuilds0 = s.neighbour_rebuilds();
        const double t0 = mush::wall_seconds();
        s.advance(steps);
        const double t = mush::wall_seconds() - t0;
        if (t < best.seconds) {
            best.seconds = t;
            best.rebuilds = s.neighbour_rebuilds() - rebuilds0;
            best.final_state = s;
        }
    }
    return best;
}

long touching_circle_pairs(const Simulation& s, long* wall_contacts) {
    long pairs = 0, walls = 0;
    for (const auto& c : s.contacts()) {
        if (c.bonded)
            continue;
        (c.circle_i < 0 ? walls : pairs) += 1;
    }
    if (wall_contacts)
        *wall_contacts = walls;
    return pairs;
}

DiskState disk_state(const Simulation& s) {
    const auto& B = s.bodies();
    return {B.position, B.velocity, B.angular_velocity};
}

nlohmann::json figures_json(const mush::bench::PackFigures& f) {
    return {{"kinetic_energy_J", f.kinetic_energy},       {"disk_contacts", f.disk_contacts},
            {"wall_contacts", f.wall_contacts},           {"mean_overlap_m", f.mean_overlap},
            {"mean_normal_force_N", f.mean_normal_force}, {"coordination", f.coordination}};
}

[[maybe_unused]] double rel(double a, double b) {
    return b != 0 ? a / b - 1 : 0;
}

} // namespace

int main(int argc, char** argv) {
    const long steps = argc > 1 ? std::atol(argv[1]) : 2000;
    const int repeats = argc > 3 ? std::max(1, std::atoi(argv[3])) : 1;
    nlohmann::json out;
    out["steps"] = steps;
    out["repeats"] = repeats;
    out["note"] = "every figure from this one run; the codes measured back to back";

    // ---- 1. mush's clump pack with its own laws -------------------------------------------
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
    Simulation clumps = generate_sample(spec, rep);
    const double gen_s = mush::wall_seconds() - tg;
    // Shake the pack a little so contacts slide and the history code runs.
    for (auto& v : clumps.mutable_bodies().velocity)
        v = {1e-4, -5e-5};
    nlohmann::json cj;
    cj["what"] = "mush: two-circle clumps, Fig. 2a elastic-plastic grain law, shear springs with "
                 "Coulomb, rolling resistance, bonded membrane, no walls (Table 3 shear stage)";
    cj["grains"] = rep.grains;
    cj["circles"] = rep.circles;
    cj["generation_s"] = gen_s;
    cj["generation_steps"] = rep.steps;
    cj["generation_grain_steps_per_s_2_threads"] = double(rep.grains) * double(rep.steps) / gen_s;
    double clump_rate[3] = {0, 0, 0};
    for (int threads : {2, 1}) {
        const Timed t = time_mush(clumps, threads, steps, repeats);
        clump_rate[threads] = double(rep.grains) * double(steps) / t.seconds;
        cj["mush_threads_" + std::to_string(threads)] = {
            {"seconds", t.seconds},
            {"grain_steps_per_s", clump_rate[threads]},
            {"circle_steps_per_s", double(rep.circles) * double(steps) / t.seconds},
            {"contacts", t.final_state.contacts().size()},
            {"neighbour_rebuilds", t.rebuilds}};
    }
    cj["speedup_2_over_1"] = clump_rate[2] / clump_rate[1];
    out["clump_pack"] = cj;

    // ---- 2. the same circles as disks, linear law: mush and LAMMPS -------------------------
    mush::bench::DiskPackSpec ds;
    ds.radii = clumps.circles().radius;
    ds.density = spec.density;
    ds.thickness = spec.shear.thickness;
    ds.timed = spec.shear;
    ds.timed.contact.plastic = false; // linear k_n,e: gran/hooke/history's law
    ds.timed.contact.rolling = ds.timed.contact.wall_rolling = 0; // it has no rolling resistance
    ds.timed.local_damping = 0;
    ds.timed.membrane_force = 0;
    mush::bench::DiskPackReport drep;
    omp_set_num_threads(2);
    const Simulation disks = make_disk_pack(ds, drep);
    const auto& law = disks.parameters().contact;
    nlohmann::json dj;
    dj["what"] = "the clump pack's circles as disks in a box of 4 fixed walls; linear law in both "
                 "codes: k_n,e, k_s = k_n,e / kappa, Coulomb mu, walls k_n,g-w, no rolling "
                 "resistance, no damping";
    dj["disks"] = disks.bodies().size();
    dj["compression_steps"] = drep.steps;
    dj["compression_s"] = drep.seconds;
    dj["compression_settled"] = drep.settled;
    dj["box_m"] = {drep.box_width, drep.box_height};
    dj["packing_fraction"] = drep.packing;
    dj["wall_stress_N_per_m"] = {drep.wall_stress_min, drep.wall_stress_max};
    dj["law"] = {{"kn_N_per_m", law.kn_elastic},
                 {"ks_N_per_m", law.kn_elastic / law.kappa},
                 {"friction", law.friction},
                 {"kn_wall_N_per_m", law.kn_wall},
                 {"ks_wall_N_per_m", law.kn_wall / law.kappa},
                 {"wall_friction", law.wall_friction},
                 {"dt_s", disks.dt()},
                 {"thickness_m", disks.parameters().thickness},
                 {"density_kg_per_m3", ds.density}};
    const size_t nd = disks.bodies().size();
    double disk_rate[3] = {0, 0, 0};
    Timed mush_t[3];
    for (int threads : {2, 1}) {
        mush_t[threads] = time_mush(disks, threads, steps, repeats);
        const Timed& t = mush_t[threads];
        disk_rate[threads] = double(nd) * double(steps) / t.seconds;
        long wall_contacts = 0;
        const long pairs = touching_circle_pairs(t.final_state, &wall_contacts);
        dj["mush_threads_" + std::to_string(threads)] = {{"seconds", t.seconds},
                                                         {"disk_steps_per_s", disk_rate[threads]},
                                                         {"disk_contacts", pairs},
                                                         {"wall_contacts", wall_contacts},
                                                         {"neighbour_rebuilds", t.rebuilds}};
    }
    dj["mush_speedup_2_over_1"] = disk_rate[2] / disk_rate[1];
    dj["mush_threads_bitwise_identical"] =
        mush_t[1].final_state.bodies().position == mush_t[2].final_state.bodies().position &&
        mush_t[1].final_state.bodies().velocity == mush_t[2].final_state.bodies().velocity;
    const auto& W = disks.walls();
    const mush::bench::BoxWalls box{W[3].a.x(), W[1].a.x(), W[0].a.y(), W[2].a.y()};
    std::vector<double> radius = disks.circles().radius, mass = disks.bodies().mass;
    const DiskState mush_end = disk_state(mush_t[2].final_state);
    const auto mush_fig = mush::bench::pack_figures(mush_end, radius, mass, box, law.kn_elastic);
    const auto start_fig =
        mush::bench::pack_figures(disk_state(disks), radius, mass, box, law.kn_elastic);
    dj["start"] = figures_json(start_fig);
    dj["mush_end"] = figures_json(mush_fig);

#ifdef MUSH_BENCH_WITH_LAMMPS
    const std::string lammps_log = argc > 2 ? std::string(argv[2]) + ".log.lammps" : "none";
    mush::bench::LammpsDiskRun lmp;
    lmp.seconds = 1e300;
    for (int r = 0; r < repeats; ++r) {
        auto run = mush::bench::run_lammps_disks(disks, 50, steps, lammps_log);
        if (run.seconds < lmp.seconds)
            lmp = std::move(run);
    }
    const auto lmp_fig = mush::bench::pack_figures(lmp.state, radius, mass, box, law.kn_elastic);
    dj["lammps_1_rank"] = {
        {"what", "LAMMPS " + std::to_string(lmp.version) +
                     " (Debian liblammps-dev), library interface, 1 MPI rank: Debian's build has "
                     "no OPENMP package, so no threads; pair gran/hooke/history, fix wall/gran "
                     "hooke/history xplane + yplane, fix nve/sphere disc, fix enforce2d, units "
                     "si, neighbor skin = mush's Verlet skin, every 1 check yes"},
        {"seconds", lmp.seconds},
        {"disk_steps_per_s", lmp.particle_steps_per_s},
        {"disk_contacts_compute_contact_atom", lmp.contacts},
        {"neighbour_builds", lmp.neighbour_builds},
        {"input", lmp.input}};
    dj["lammps_end"] = figures_json(lmp_fig);
    dj["ratio_mush_2_threads_over_lammps_1_rank"] = disk_rate[2] / lmp.particle_steps_per_s;
    dj["ratio_mush_1_thread_over_lammps_1_rank"] = disk_rate[1] / lmp.particle_steps_per_s;
    dj["ratio_mush_clumps_2_threads_per_circle_over_lammps_disks"] =
        clump_rate[2] * double(rep.circles) / double(rep.grains) / lmp.particle_steps_per_s;
    double d_mean = 0;
    for (double r : radius)
        d_mean += 2 * r / double(nd);
    dj["same_system"] = {
        {"kinetic_energy_mush_over_lammps_minus_1",
         rel(mush_fig.kinetic_energy, lmp_fig.kinetic_energy)},
        {"disk_contacts_mush_minus_lammps", mush_fig.disk_contacts - lmp_fig.disk_contacts},
        {"mean_normal_force_mush_over_lammps_minus_1",
         rel(mush_fig.mean_normal_force, lmp_fig.mean_normal_force)},
        {"max_position_difference_over_mean_diameter",
         mush::bench::max_position_difference(mush_end, lmp.state) / d_mean},
        {"max_displacement_in_run_over_mean_diameter",
         mush::bench::max_position_difference(mush_end, disk_state(disks)) / d_mean}};
#else
    dj["lammps_1_rank"] = "not built: LAMMPS (liblammps-dev) not found at configure time";
#endif
    out["disk_pack"] = dj;

    const std::string text = out.dump(2);
    if (argc > 2)
        std::ofstream(argv[2]) << text << "\n";
    // Headline lines, then the whole record.
    std::printf("clump pack (%d grains, %d circles, mush's laws): %.3g grain-steps/s (%.3g "
                "circle-steps/s) on 2 threads, %.3g (%.3g) on 1 thread\n",
                rep.grains, rep.circles, clump_rate[2],
                clump_rate[2] * rep.circles / double(rep.grains), clump_rate[1],
                clump_rate[1] * rep.circles / double(rep.grains));
    std::printf("disk pack (%zu disks, linear law): mush %.3g disk-steps/s on 2 threads, %.3g on 1 "
                "thread\n",
                nd, disk_rate[2], disk_rate[1]);
#ifdef MUSH_BENCH_WITH_LAMMPS
    std::printf("disk pack: LAMMPS gran/hooke/history %.3g disk-steps/s on 1 rank; mush(2 "
                "threads) / LAMMPS = %.3g, mush(1 thread) / LAMMPS(1 rank) = %.3g\n",
                lmp.particle_steps_per_s, disk_rate[2] / lmp.particle_steps_per_s,
                disk_rate[1] / lmp.particle_steps_per_s);
    std::printf("same system after the timed steps: contacts mush %ld / LAMMPS %ld, kinetic "
                "energy %.6g / %.6g J, mean normal force %.6g / %.6g N\n",
                mush_fig.disk_contacts, lmp_fig.disk_contacts, mush_fig.kinetic_energy,
                lmp_fig.kinetic_energy, mush_fig.mean_normal_force, lmp_fig.mean_normal_force);
#endif
    std::printf("%s\n", text.c_str());
    return 0;
}

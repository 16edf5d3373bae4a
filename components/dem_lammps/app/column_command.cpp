#include "app/column_command.hpp"

#include "app/options.hpp"
#include "common/error.hpp"
#include "common/options.hpp"
#include "common/run_directory.hpp"
#include "coupling/coupled_mode.hpp"
#include "engine/engine.hpp"
#include "engine/mirror.hpp"
#include "exchange/endpoint.hpp"
#include "generate/column_options.hpp"
#include "generate/disk_column.hpp"
#include "io/snapshot.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <sstream>

namespace mush::dem_lammps::app {

namespace {
constexpr size_t bottom = 0, lid = 2; // mush-dem's column walls: 0 bottom, 1 right, 2 lid, 3 left

double height(const Engine& e) {
    const auto w = e.walls();
    return w[lid].a.y() - w[bottom].a.y();
}

// mush-dem's settle_column with the LAMMPS engine: chunks of 200 steps until the fastest disk
// and the lid are slower than `speed` and the lid stress is within 0.1% of its target.
int64_t settle(Engine& e, double speed, int64_t max_steps, bool* settled) {
    int64_t steps = 0;
    *settled = false;
    while (steps < max_steps) {
        e.advance(200);
        steps += 200;
        const WallState w = e.walls()[lid];
        if (e.max_speed() < speed && w.velocity.norm() < speed &&
            std::fabs(w.stress() - w.target_stress) < 1e-3 * w.target_stress) {
            *settled = true;
            break;
        }
    }
    return steps;
}

EngineSettings settings(const mush::Options& o, RunDirectory& dir, const std::string& stem) {
    EngineSettings s;
    if (o.get_flag("lammps.log"))
        s.log_path = dir.file(stem + ".log.lammps").string();
    return s;
}
} // namespace

int column_command(const mush::Options& o) {
    const double t_start = wall_seconds();
    const std::string stage = o.get_text("column.stage");
    const std::string input = o.get_text("run.input");
    RunDirectory dir(o.get_text("out"));
    dir.log().line("mush-dem-lammps column, stage " + stage + " in " + dir.path().string());
    dir.write_text("config.ini", o.to_ini());
    Summary summary;
    summary.program("mush-dem-lammps");
    summary.config(o.to_json());
    const double settle_speed = o.get_real("column.settle_speed");
    const int64_t max_steps = o.get_integer("column.max_steps");

    mush::dem::Simulation sim = input.empty() ? [&] {
        // The placement and first compression are mush-dem's generator (mush_dem library,
        // the same disks either engine starts from); LAMMPS then settles the column again
        // under its own contact law before anything is measured.
        const mush::dem::DiskColumnSpec s = mush::dem::column_spec(o);
        mush::dem::DiskColumnReport rep;
        const double t0 = wall_seconds();
        mush::dem::Simulation gen = mush::dem::generate_disk_column(s, rep);
        summary.wall_time("generate_mush_dem", wall_seconds() - t0);
        summary.set("disks", s.disks);
        summary.set("generation_steps_mush_dem", rep.steps);
        if (!rep.settled)
            throw RuntimeFailure("column did not settle in mush-dem's generator; raise "
                                 "column.max_steps or column.settle_speed");
        return gen;
    }()
                                                : mush::dem::io::read_snapshot(input);
    if (sim.walls().size() < 4 || sim.walls()[lid].mode != mush::dem::WallMode::Servo)
        throw InputError("run.input '" + input +
                         "' is not a column (wall 2 must be the servo lid; make one with "
                         "column.stage = generate)");
    DiskProblem problem = problem_from_options(sim, input.empty() ? "the column" : input, o);
    const double dry_dt = o.get_real("dem.dt_safety") * sim.critical_timestep();
    const double preload = problem.walls[lid].target_stress;
    double disk_area = 0;
    for (double r : problem.radius)
        disk_area += std::numbers::pi * r * r;
    const double width = problem.walls[lid].stress_length;

    if (input.empty()) {
        DiskProblem dry = problem;
        dry.dt = dry_dt;
        dry.local_damping = o.get_real("column.settle_damping");
        Engine e(dry, settings(o, dir, "settle"));
        bool ok = false;
        const double t0 = wall_seconds();
        const int64_t steps = settle(e, settle_speed, max_steps, &ok);
        summary.wall_time("settle", wall_seconds() - t0);
        summary.set("settle_steps", steps);
        summary.set("settled", ok);
        if (!ok)
            throw RuntimeFailure("the column did not settle in LAMMPS at the preload in " +
                                 std::to_string(steps) + " steps; raise column.max_steps");
        e.stop_all();
        mirror(e, sim);
        problem = problem_from_options(sim, "the settled column", o);
        mush::dem::io::write_snapshot(sim, dir.file("column.h5"));
        summary.set("column_height_m", height(e));
        summary.set("packing_fraction", disk_area / (width * height(e)));
        summary.set("preload_stress_N_per_m", e.walls()[lid].stress());
    }
    const double h0 = problem.walls[lid].a.y() - problem.walls[bottom].a.y();
    summary.set("initial_height_m", h0);
    summary.set("packing_fraction", disk_area / (width * h0));

    if (stage == "load") {
        DiskProblem dry = problem;
        dry.dt = dry_dt;
        dry.local_damping = o.get_real("column.settle_damping");
        Engine e(dry, settings(o, dir, "load"));
        e.set_target_stress(lid, preload + o.get_real("column.load"));
        bool ok = false;
        const double t0 = wall_seconds();
        const int64_t steps = settle(e, settle_speed, max_steps, &ok);
        summary.wall_time("load", wall_seconds() - t0);
        const double h1 = height(e), strain = (h0 - h1) / h0;
        const double modulus = o.get_real("column.load") / strain;
        summary.set("load_steps", steps);
        summary.set("load_settled", ok);
        summary.set("final_height_m", h1);
        summary.set("oedometric_strain", strain);
        summary.set("oedometric_modulus_N_per_m", modulus);
        summary.set("lid_stress_N_per_m", e.walls()[lid].stress());
        char line[200];
        std::snprintf(line, sizeof line,
                      "LAMMPS dry load step %.6g N/m: strain %.6g, E_oed %.6g N/m (2D), "
                      "settled=%d",
                      o.get_real("column.load"), strain, modulus, int(ok));
        dir.log().line(line);
        std::fprintf(stderr, "%s\n", line);
        if (!ok)
            throw RuntimeFailure(std::string("the dry load step did not settle: ") + line);
        mirror(e, sim);
        mush::dem::io::write_snapshot(sim, dir.file("loaded.h5"));
    } else if (stage == "consolidate" || stage == "hold") {
        const bool hold = stage == "hold";
        if (o.source("dem.dt") == "default")
            problem.dt = dry_dt;
        Engine e(problem, settings(o, dir, stage));
        const double load = o.get_real("column.load");
        const double ramp = o.get_real("column.load_ramp_time");
        const double t_load = e.time();
        auto set_load = [&] {
            if (hold)
                return;
            const double f = ramp > 0 ? std::min(1.0, (e.time() - t_load) / ramp) : 1.0;
            e.set_target_stress(lid, preload + f * load);
        };
        set_load();
        if (hold) {
            e.stop_all();
            e.hold_wall(lid);
        }
        std::ostringstream series;
        series.precision(12);
        series << "# coupling_step time_s lid_height_m lid_stress_N_per_m max_speed_m_per_s\n";
        auto row = [&](long k) {
            series << k << " " << e.time() << " " << height(e) << " " << e.walls()[lid].stress()
                   << " " << e.max_speed() << "\n";
        };
        row(0);
        long done = 0;
        if (!o.get_text("couple.prefix").empty()) {
            CoupledModeHooks hooks;
            hooks.after_step = [&](long k) {
                row(k);
                set_load();
            };
            hooks.checkpoint = [&](long k) {
                mirror(e, sim);
                mush::dem::io::write_snapshot(
                    sim, exchange::checkpoint_path(o.get_text("couple.checkpoint_dir"), k));
            };
            if (hold)
                hooks.advance = [](long) {};
            done = run_coupled(e, problem.id, o.get_text("couple.prefix"),
                               o.get_real("couple.timeout_s"), o.get_integer("couple.substeps"),
                               hooks, o.get_real("couple.startup_timeout_s"));
        } else {
            for (long k = 1; k <= o.get_integer("column.steps"); ++k) {
                if (!hold)
                    e.advance(1);
                set_load();
                row(k);
                done = k;
            }
        }
        summary.set("coupling_steps", done);
        summary.set("final_height_m", height(e));
        summary.set("settlement_m", h0 - height(e));
        summary.set("lid_stress_N_per_m", e.walls()[lid].stress());
        dir.write_text("column_series.dat", series.str());
        mirror(e, sim);
        mush::dem::io::write_snapshot(sim, dir.file("final.h5"));
    }
    summary.set("engine", "LAMMPS");
    summary.set("preload_stress_N_per_m", preload);
    summary.set("load_step_N_per_m", o.get_real("column.load"));
    summary.wall_time("total", wall_seconds() - t_start);
    summary.write(dir);
    return 0;
}

} // namespace mush::dem_lammps::app

#include "app/run_command.hpp"

#include "app/column_command.hpp"
#include "app/options.hpp"
#include "common/error.hpp"
#include "common/options.hpp"
#include "common/progress.hpp"
#include "common/run_directory.hpp"
#include "coupling/coupled_mode.hpp"
#include "engine/engine.hpp"
#include "engine/mirror.hpp"
#include "exchange/endpoint.hpp"
#include "generate/column_options.hpp"
#include "io/snapshot.hpp"
#include "walls/push_plate.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <sstream>

namespace mush::dem_lammps::app {

namespace {

void gnuplot(RunDirectory& dir, const std::string& name, const std::string& script) {
    dir.write_text(name, script);
    const std::string cmd =
        "cd '" + dir.path().string() + "' && gnuplot '" + name + "' > /dev/null 2>&1";
    if (std::system(cmd.c_str()) != 0)
        dir.log().line("gnuplot failed or missing: " + name + " kept for redrawing");
}

} // namespace

int run_command(int argc, char** argv) {
    mush::Options opts("mush-dem-lammps",
                       "The DEM role played by LAMMPS (C library interface): 2D disks with linear "
                       "spring-slider contacts (pair granular with rolling resistance, or "
                       "gran/hooke/history), walls and the push plate (fix wall/gran/region), the "
                       "coupler's forces each step (fix external). Usage: mush-dem-lammps "
                       "[config.ini...] --run.input=sample.h5 [--key=value...]. SI units; 2D "
                       "stresses in N/m. Lacks mush-dem's clumps, Fig. 2a law and membrane.");
    declare_options(opts);
    dem::declare_column_options(opts);
    exchange::declare_coupling_options(opts);
    if (!opts.parse(argc, argv))
        return 0;
    refuse_missing_features(opts);
    if (opts.get_text("run.mode") == "column")
        return column_command(opts);
    const std::string input = opts.get_text("run.input");
    if (input.empty())
        throw InputError("run.input is empty: mush-dem-lammps needs a mush-dem sample.h5 or "
                         "snapshot of disks (it does not generate samples)");

    const double t_start = wall_seconds();
    mush::dem::Simulation sim = mush::dem::io::read_snapshot(input);
    RunDirectory dir(opts.get_text("out"));
    dir.log().line("mush-dem-lammps " + opts.get_text("run.mode") + " of " + input + " in " +
                   dir.path().string());
    dir.write_text("config.ini", opts.to_ini());
    Summary summary;
    summary.program("mush-dem-lammps");
    summary.config(opts.to_json());

    int32_t plate = -1;
    for (size_t w = 0; w < sim.walls().size(); ++w)
        if (sim.walls()[w].mode == mush::dem::WallMode::Prescribed &&
            sim.walls()[w].velocity.y() > 0)
            plate = int32_t(w);
    if (plate < 0 && opts.get_text("run.mode") == "shear")
        plate = mush::dem::add_push_plate(sim, opts.get_real("shear.plate_x_min"),
                                          opts.get_real("shear.plate_x_max"),
                                          opts.get_real("shear.plate_speed"));
    DiskProblem problem = problem_from_options(sim, input, opts);
    EngineSettings settings;
    if (opts.get_flag("lammps.log"))
        settings.log_path = dir.file("log.lammps").string();
    Engine engine(problem, settings);
    dir.log().line("LAMMPS " + std::to_string(engine.lammps().version()) + ", " +
                   std::to_string(problem.size()) + " disks, " +
                   std::to_string(problem.walls.size()) + " walls, pair " + problem.pair_style +
                   ", dt " + std::to_string(problem.dt) + " s");

    const double d_mean = 2 * problem.mean_radius();
    const double speed = plate >= 0 ? problem.walls[size_t(plate)].velocity.y() : 0;
    int64_t total = opts.get_integer("shear.max_steps");
    if (total == 0 && speed > 0)
        total =
            int64_t(std::ceil(opts.get_real("shear.displacement") * d_mean / (speed * problem.dt)));
    if (total == 0 && opts.get_text("couple.prefix").empty())
        throw InputError("run.mode = free needs shear.max_steps > 0 (no plate sets the length)");
    // Without a plate under the coupler the run length is the coupler's: one row per coupling
    // step, a snapshot at the end only (unless set).
    const int64_t unknown_length = std::numeric_limits<int64_t>::max() / 2;
    const int64_t snap_every = opts.get_integer("output.snapshot_every") > 0
                                   ? opts.get_integer("output.snapshot_every")
                               : total > 0 ? std::max<int64_t>(1, total / 10)
                                           : unknown_length;
    const int64_t row_every = opts.get_integer("output.series_every") > 0
                                  ? opts.get_integer("output.series_every")
                              : total > 0 ? std::max<int64_t>(1, total / 1000)
                                          : opts.get_integer("couple.substeps");
    const double y_plate0 = plate >= 0 ? problem.walls[size_t(plate)].a.y() : 0;
    const int64_t step0 = sim.step_count();

    std::ostringstream series;
    series << "step,time_s,plate_displacement_m,plate_displacement_d,plate_stress_N_per_m,"
              "kinetic_energy_J,contacts,max_speed_m_per_s,broken_bonds\n";
    mush::dem::io::XdmfSeries xdmf(dir.path());
    auto write_row = [&] {
        double disp = 0, stress = 0;
        if (plate >= 0) {
            const WallState w = engine.walls()[size_t(plate)];
            disp = w.a.y() - y_plate0;
            stress = w.stress();
        }
        series << step0 + engine.step_count() << "," << engine.time() << "," << disp << ","
               << disp / d_mean << "," << stress << "," << engine.kinetic_energy() << ","
               << engine.contact_count() << "," << engine.max_speed() << ",0\n";
    };
    auto write_snapshot = [&] {
        char name[64];
        std::snprintf(name, sizeof name, "snapshot_%09lld.h5",
                      (long long)(step0 + engine.step_count()));
        mirror(engine, sim);
        mush::dem::io::write_snapshot(sim, dir.file(name));
        xdmf.add(sim, name);
        dir.write_text("timeseries.csv", series.str());
    };

    const double t0 = wall_seconds();
    if (!opts.get_text("couple.prefix").empty()) {
        const long n_sub = opts.get_integer("couple.substeps");
        const long rows = std::max<long>(1, long(row_every / n_sub));
        const long snaps = std::max<long>(1, long(snap_every / n_sub));
        CoupledModeHooks hooks;
        hooks.after_step = [&](long k) {
            if (k % rows == 0)
                write_row();
            if (k % snaps == 0)
                write_snapshot();
        };
        hooks.checkpoint = [&](long k) {
            // Positions and velocities in mush-dem's snapshot format; LAMMPS's contact history
            // is not in it, so couple.restart is refused (refuse_missing_features).
            mirror(engine, sim);
            mush::dem::io::write_snapshot(
                sim, exchange::checkpoint_path(opts.get_text("couple.checkpoint_dir"), k));
        };
        const long done = run_coupled(engine, problem.id, opts.get_text("couple.prefix"),
                                      opts.get_real("couple.timeout_s"), n_sub, hooks,
                                      opts.get_real("couple.startup_timeout_s"));
        summary.set("coupling_steps", done);
        write_row();
        write_snapshot();
    } else {
        Progress prog(opts.get_text("run.mode"), double(total), "steps", &dir.log());
        write_row();
        for (int64_t k = 0; k < total;) {
            const int64_t next_row = std::min<int64_t>((k / row_every + 1) * row_every, total);
            const int64_t next_snap = std::min<int64_t>((k / snap_every + 1) * snap_every, total);
            const int64_t to = std::min(next_row, next_snap);
            engine.advance(long(to - k));
            k = to;
            if (k % row_every == 0 || k == total) {
                write_row();
                prog.update(double(k));
            }
            if (k % snap_every == 0 || k == total)
                write_snapshot();
        }
        prog.finish();
    }
    const double wall = wall_seconds() - t0;
    dir.write_text("in.lammps", [&] {
        std::string s = "# LAMMPS input as given through the library interface by "
                        "mush-dem-lammps (atoms created with lammps_create_atoms)\n";
        for (const auto& l : engine.lammps().history())
            s += l + "\n";
        return s;
    }());
    summary.wall_time("run", wall);
    summary.set("engine", "LAMMPS " + std::to_string(engine.lammps().version()));
    summary.set("lammps_pair_style", problem.pair_style);
    summary.set("lammps_packages", lammps_packages());
    summary.set("steps", engine.step_count());
    summary.set("grains", problem.size());
    summary.set("dt_s", problem.dt);
    summary.set("particle_steps_per_s",
                wall > 0 ? double(problem.size()) * double(engine.step_count()) / wall : 0.0);
    const Vec2 p = engine.momentum();
    summary.set("momentum_x", p.x());
    summary.set("momentum_y", p.y());
    summary.set("kinetic_energy_J", engine.kinetic_energy());
    summary.set("contacts", engine.contact_count());
    summary.set("mean_diameter_m", d_mean);
    if (plate >= 0) {
        const WallState w = engine.walls()[size_t(plate)];
        summary.set("plate_displacement_m", w.a.y() - y_plate0);
        summary.set("plate_stress_N_per_m", w.stress());
    }
    gnuplot(dir, "plate_stress.gp",
            "set terminal pngcairo size 900,600\nset output 'plate_stress.png'\nset datafile "
            "separator ','\nset xlabel 'plate displacement / mean d'\nset ylabel 'plate stress "
            "(N/m)'\nplot 'timeseries.csv' using 4:5 skip 1 with lines title 'push plate "
            "(LAMMPS)'\n");
    summary.wall_time("total", wall_seconds() - t_start);
    summary.write(dir);
    return 0;
}

} // namespace mush::dem_lammps::app

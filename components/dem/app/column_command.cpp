#include "app/column_command.hpp"

#include "app/config.hpp"
#include "common/error.hpp"
#include "common/run_directory.hpp"
#include "coupling/coupled_mode.hpp"
#include "exchange/endpoint.hpp"
#include "generate/column_options.hpp"
#include "generate/disk_column.hpp"
#include "io/snapshot.hpp"
#include "walls/servo.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

namespace mush::dem::app {

int column_command(const mush::Options& o) {
    const double t_start = wall_seconds();
    RunDirectory dir(o.get_text("out"));
    const std::string stage = o.get_text("column.stage");
    dir.log().line("mush-dem column, stage " + stage + " in " + dir.path().string());
    dir.write_text("config.ini", o.to_ini());
    Summary summary;
    summary.program("mush-dem");
    summary.config(o.to_json());

    const std::string input = o.get_text("run.input");
    const std::string couple_restart = o.get_text("couple.restart");
    Simulation sim = [&] {
        if (!couple_restart.empty())
            return io::read_snapshot(couple_restart);
        if (!input.empty())
            return io::read_snapshot(input);
        const DiskColumnSpec s = column_spec(o);
        DiskColumnReport rep;
        const double t0 = wall_seconds();
        Simulation gen = generate_disk_column(s, rep);
        summary.wall_time("generate", wall_seconds() - t0);
        summary.set("disks", s.disks);
        summary.set("generation_steps", rep.steps);
        summary.set("settled", rep.settled);
        summary.set("settle_max_speed_m_per_s", rep.max_speed);
        summary.set("preload_stress_N_per_m", rep.lid_stress);
        summary.set("column_height_m", rep.height);
        summary.set("packing_fraction", rep.packing);
        char line[256];
        std::snprintf(line, sizeof line,
                      "column of %d disks: height %.6g m, packing %.4f, lid stress %.6g N/m, "
                      "%lld steps, settled=%d",
                      s.disks, rep.height, rep.packing, rep.lid_stress, (long long)rep.steps,
                      int(rep.settled));
        dir.log().line(line);
        std::fprintf(stderr, "%s\n", line);
        if (!rep.settled)
            throw RuntimeFailure(std::string("column did not settle: ") + line +
                                 "; raise column.max_steps or column.settle_speed");
        gen.advance(0);
        io::write_snapshot(gen, dir.file("column.h5"));
        return gen;
    }();
    if (sim.walls().size() < 4 || sim.walls()[2].mode != WallMode::Servo)
        throw InputError("run.input '" + input +
                         "' is not a column (wall 2 must be the servo "
                         "lid; make one with column.stage = generate)");
    const double h0 = column_height(sim);
    const double preload = sim.walls()[2].target_stress;
    summary.set("initial_height_m", h0);

    if (stage == "load") {
        // The oedometric stiffness of the dry column for exactly the load step of the
        // consolidation: E_oed = d sigma / (d h / h).
        Parameters p = sim.parameters();
        p.local_damping = o.get_real("column.settle_damping");
        p.dt = 0;
        sim.set_parameters(p);
        sim.walls()[2].target_stress = preload + o.get_real("column.load");
        bool settled = false;
        const int64_t steps = settle_column(sim, o.get_real("column.settle_speed"),
                                            o.get_integer("column.max_steps"), &settled);
        const double h1 = column_height(sim);
        const double strain = (h0 - h1) / h0;
        const double modulus = o.get_real("column.load") / strain;
        summary.set("load_steps", steps);
        summary.set("load_settled", settled);
        summary.set("final_height_m", h1);
        summary.set("oedometric_strain", strain);
        summary.set("oedometric_modulus_N_per_m", modulus);
        summary.set("lid_stress_N_per_m", measured_stress(sim.walls()[2], sim.walls()));
        char line[200];
        std::snprintf(line, sizeof line,
                      "dry load step %.6g N/m: strain %.6g, E_oed %.6g N/m "
                      "(2D), settled=%d",
                      o.get_real("column.load"), strain, modulus, int(settled));
        dir.log().line(line);
        std::fprintf(stderr, "%s\n", line);
        if (!settled)
            throw RuntimeFailure(std::string("the dry load step did not settle: ") + line);
        io::write_snapshot(sim, dir.file("loaded.h5"));
    } else if (stage == "consolidate" || stage == "hold") {
        const bool hold = stage == "hold";
        Parameters p = sim.parameters();
        p.local_damping = o.get_real("dem.damping");
        if (o.source("dem.dt") != "default")
            p.dt = o.get_real("dem.dt");
        sim.set_parameters(p);
        // The load: a step, or a linear ramp over column.load_ramp_time from the stage's start
        // (a ramp as long as the column's undrained wave period leaves little ringing).
        const double load = o.get_real("column.load"), ramp = o.get_real("column.load_ramp_time");
        const double t_load = sim.time();
        auto set_load = [&] {
            if (hold)
                return;
            const double f = ramp > 0 ? std::min(1.0, (sim.time() - t_load) / ramp) : 1.0;
            sim.walls()[2].target_stress = preload + f * load;
        };
        set_load();
        Bodies& B = sim.mutable_bodies();
        if (hold) {
            std::fill(B.velocity.begin(), B.velocity.end(), Vec2{0, 0});
            std::fill(B.angular_velocity.begin(), B.angular_velocity.end(), 0.0);
            sim.walls()[2].mode = WallMode::Prescribed;
            sim.walls()[2].velocity = {0, 0};
        }
        std::ostringstream series;
        series.precision(12);
        series << "# coupling_step time_s lid_height_m lid_stress_N_per_m max_speed_m_per_s\n";
        auto row = [&](long k) {
            series << k << " " << sim.time() << " " << column_height(sim) << " "
                   << measured_stress(sim.walls()[2], sim.walls()) << " " << sim.max_speed()
                   << "\n";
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
                io::write_snapshot(
                    sim, exchange::checkpoint_path(o.get_text("couple.checkpoint_dir"), k));
            };
            if (hold)
                hooks.advance = [](long) {};
            done = run_coupled(sim, o.get_text("couple.prefix"), o.get_real("couple.timeout_s"),
                               o.get_integer("couple.substeps"), hooks,
                               o.get_real("couple.startup_timeout_s"));
        } else {
            for (long k = 1; k <= o.get_integer("column.steps"); ++k) {
                if (!hold)
                    sim.step();
                set_load();
                row(k);
                done = k;
            }
        }
        summary.set("coupling_steps", done);
        summary.set("final_height_m", column_height(sim));
        summary.set("settlement_m", h0 - column_height(sim));
        summary.set("lid_stress_N_per_m", measured_stress(sim.walls()[2], sim.walls()));
        dir.write_text("column_series.dat", series.str());
        sim.advance(0);
        io::write_snapshot(sim, dir.file("final.h5"));
    }
    summary.set("preload_stress_N_per_m", preload);
    summary.set("load_step_N_per_m", o.get_real("column.load"));
    summary.set("dt_s", sim.dt());
    summary.wall_time("total", wall_seconds() - t_start);
    summary.write(dir);
    return 0;
}

} // namespace mush::dem::app

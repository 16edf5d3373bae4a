#include "app/run_command.hpp"

#include "app/column_command.hpp"
#include "app/config.hpp"
#include "app/free_disk_command.hpp"
#include "common/error.hpp"
#include "common/progress.hpp"
#include "common/run_directory.hpp"
#include "common/threads.hpp"
#include "coupling/coupled_mode.hpp"
#include "exchange/endpoint.hpp"
#include "generate/column_options.hpp"
#include "io/snapshot.hpp"
#include "walls/push_plate.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <numbers>
#include <sstream>

namespace mush::dem::app {

namespace {

// A shear run from a stored sample keeps the sample's parameters, except the keys set by hand
// (in the INI or on the command line): those win, as a PFC or LAMMPS user changes a property
// after restoring a state. Until session 21 they were ignored without a word (a sample
// sheared with --dem.friction=0.2 ran at the friction it was generated with); dt, damping,
// window friction and the membrane's reference are set above. The thickness sets the grains'
// masses, which the sample fixed: a different one is refused. A different dem.kn_elastic moves
// F_y = k_n,e U_y, and the membrane's F_N with it (its fraction of F_y is the generation's).
// dem.yield_increment and
// dem.initial_contact_force are not among them: the generation turned them into the sample's
// U_0, U_y = U_0 + the increment, F_y and F_N, which are stored (generate again to change them).
void apply_set_contact_keys(const Options& opts, Parameters& p, const std::string& sample,
                            Log& log) {
    const Parameters wanted = shear_parameters(opts);
    using Field = double& (*)(Parameters&);
    const std::pair<const char*, Field> keys[] = {
        {"dem.kn_elastic", [](Parameters& q) -> double& { return q.contact.kn_elastic; }},
        {"dem.kn_plastic", [](Parameters& q) -> double& { return q.contact.kn_plastic; }},
        {"dem.kn_membrane", [](Parameters& q) -> double& { return q.contact.kn_membrane; }},
        {"dem.kn_wall", [](Parameters& q) -> double& { return q.contact.kn_wall; }},
        {"dem.kappa", [](Parameters& q) -> double& { return q.contact.kappa; }},
        {"dem.friction", [](Parameters& q) -> double& { return q.contact.friction; }},
        {"dem.rolling", [](Parameters& q) -> double& { return q.contact.rolling; }},
        {"dem.wall_friction", [](Parameters& q) -> double& { return q.contact.wall_friction; }},
        {"dem.wall_rolling", [](Parameters& q) -> double& { return q.contact.wall_rolling; }},
        {"dem.bond_kn", [](Parameters& q) -> double& { return q.bond.normal_stiffness_per_area; }},
        {"dem.bond_radius", [](Parameters& q) -> double& { return q.bond.radius_multiplier; }},
        {"dem.bond_tensile", [](Parameters& q) -> double& { return q.bond.tensile_strength; }},
        {"dem.bond_shear", [](Parameters& q) -> double& { return q.bond.shear_strength; }},
        {"dem.liquid_density", [](Parameters& q) -> double& { return q.liquid_density; }},
    };
    Parameters want = wanted;
    const double kn_stored = p.contact.kn_elastic;
    for (const auto& [key, field] : keys) {
        if (opts.source(key) == "default")
            continue;
        double& have = field(p);
        const double set = field(want);
        if (have != set) {
            log.line(std::string(key) + " = " + std::to_string(set) + " (set) replaces the " +
                     std::to_string(have) + " stored with " + sample);
            have = set;
        }
    }
    p.bond.kappa = p.contact.kappa;
    // The membrane's F_N is a fraction of F_y = k_n,e U_y (Table 3: 0.25): a stiffness set by
    // hand moves F_y with it, so F_N follows, and the fraction stays the generation's.
    if (p.contact.kn_elastic != kn_stored && kn_stored > 0) {
        const double fn = p.membrane_force * p.contact.kn_elastic / kn_stored;
        log.line("dem.membrane_force F_N = " + std::to_string(fn) + " N follows dem.kn_elastic (" +
                 std::to_string(p.membrane_force) + " N stored with " + sample +
                 "): F_N / F_y stays " +
                 std::to_string(p.membrane_force / (kn_stored * p.contact.yield_overlap)));
        p.membrane_force = fn;
    }
    if (opts.source("dem.gravity") != "default" && p.gravity.y() != wanted.gravity.y()) {
        log.line("dem.gravity = " + std::to_string(-wanted.gravity.y()) + " (set) replaces the " +
                 std::to_string(-p.gravity.y()) + " stored with " + sample);
        p.gravity = wanted.gravity;
    }
    if (opts.source("dem.thickness") != "default" && wanted.thickness != p.thickness)
        throw InputError("dem.thickness = " + std::to_string(wanted.thickness) + " m, but " +
                         sample + " was generated at " + std::to_string(p.thickness) +
                         " m (its grains' masses carry it): leave dem.thickness out, or "
                         "generate the sample again");
}

// Mean equivalent diameter of the grains, from the exact union area of each clump.
double mean_diameter(const Simulation& sim) {
    const auto& B = sim.bodies();
    const auto& C = sim.circles();
    double sum = 0;
    for (size_t b = 0; b < B.size(); ++b) {
        std::vector<CircleShape> shape;
        for (int32_t c = B.circle_begin[b]; c < B.circle_begin[b + 1]; ++c)
            shape.push_back({C.offset[size_t(c)], C.radius[size_t(c)]});
        sum += std::sqrt(4 * union_moments(shape).area / std::numbers::pi);
    }
    return B.size() ? sum / double(B.size()) : 0;
}

// Draws with gnuplot (pngcairo) if it is installed; the script stays in the run directory.
void gnuplot(const RunDirectory& dir, const std::string& script_name, const std::string& script) {
    dir.write_text(script_name, script);
    const std::string cmd = "cd '" + dir.path().string() + "' && gnuplot '" + script_name +
                            "' > /dev/null 2>&1";
    if (std::system(cmd.c_str()) != 0)
        const_cast<RunDirectory&>(dir).log().line("gnuplot failed or missing: " + script_name +
                                                  " kept for redrawing");
}

void write_grain_picture(RunDirectory& dir, const Simulation& sim, const std::string& stem) {
    std::ostringstream grains, membrane, chains;
    const auto& C = sim.circles();
    const auto& B = sim.bodies();
    grains << "# x_m y_m radius_m\n";
    membrane << "# x_m y_m radius_m (membrane circles)\n";
    for (size_t c = 0; c < C.size(); ++c) {
        auto& os = B.group[size_t(C.body[c])] == BodyGroup::Membrane ? membrane : grains;
        os << C.position[c].x() << " " << C.position[c].y() << " " << C.radius[c] << "\n";
    }
    dir.write_text(stem + "_grains.dat", grains.str());
    dir.write_text(stem + "_membrane.dat", membrane.str());
    gnuplot(dir, stem + ".gp",
            "set terminal pngcairo size 1200,1200\nset output '" + stem + ".png'\n"
            "set size ratio -1\nset xlabel 'x (m)'\nset ylabel 'y (m)'\nunset key\n"
            "plot '" + stem + "_grains.dat' using 1:2:3 with circles lc rgb '#808080' fs solid 0.5,"
            " '" + stem + "_membrane.dat' using 1:2:3 with circles lc rgb 'red' fs solid 0.7\n");
}

} // namespace

int run_command(int argc, char** argv) {
    mush::Options opts("mush-dem",
                       "2D DEM of semi-solid grains (two-circle clumps, Fig. 2a contacts, "
                       "membrane, push plate). Usage: mush-dem [validate case...] | "
                       "[config.ini...] [--key=value...]. SI units; 2D stresses in N/m; the "
                       "out-of-plane thickness dem.thickness defaults to 1 m as in PFC2D.");
    declare_options(opts);
    exchange::declare_coupling_options(opts);
    opts.text("run.mode", "generate",
              "generate a sample, shear it with the push plate, a disk column (column.*) or "
              "one free disk (free_disk.*)",
              {"generate", "shear", "column", "free_disk"});
    declare_column_options(opts);
    declare_free_disk_options(opts);
    opts.text("run.input", "", "shear: sample snapshot (sample.h5 of a generate run); empty: "
                               "generate first");
    opts.real("shear.plate_speed", 30e-6, "m/s", "push-plate speed (paper: 30 um/s)", 0, 1e3,
              true);
    opts.real("shear.plate_x_min", 0.25, "1", "plate start, fraction of the sample width", 0, 1);
    opts.real("shear.plate_x_max", 0.75, "1", "plate end, fraction of the sample width", 0, 1);
    opts.real("shear.plate_tilt", 0, "rad",
              "plate face turned counter-clockwise (positive: right end higher) about its "
              "higher end, which touches the lowest grain; still driven along +y", -0.39, 0.39);
    opts.real("shear.displacement", 0.1, "1", "plate travel in mean grain diameters", 0, 1e6,
              true);
    opts.real("shear.hold_time", 0, "s",
              "the plate waits this long before it moves: the pack settles from its generated "
              "state first (with the liquid, in a coupled run); displacement counts from its start",
              0, 1e6);
    opts.integer("shear.max_steps", 0, "1", "step limit (0: as the displacement requires)", 0);
    opts.integer("output.snapshot_every", 0, "1", "steps between snapshots (0: 10 per run)", 0);
    opts.integer("output.series_every", 0, "1", "steps between time-series rows (0: 1000 per "
                                                "run)", 0);
    declare_threads(opts);
    opts.text("out", "dem-run", "output directory");
    opts.text("restart", "", "snapshot to continue a shear run from (time and step kept)");
    if (!opts.parse(argc, argv))
        return 0;
    apply_threads(opts);

    if (opts.get_text("run.mode") == "column")
        return column_command(opts);
    if (opts.get_text("run.mode") == "free_disk")
        return free_disk_command(opts);

    const double t_start = wall_seconds();
    RunDirectory dir(opts.get_text("out"));
    dir.log().line("mush-dem " + opts.get_text("run.mode") + " in " + dir.path().string());
    dir.write_text("config.ini", opts.to_ini());
    Summary summary;
    summary.program("mush-dem");
    summary.config(opts.to_json());
    const std::string mode = opts.get_text("run.mode");
    const std::string restart = opts.get_text("restart");

    auto generate = [&]() {
        SampleSpec spec = sample_spec(opts);
        GenerationReport rep;
        Progress prog("generate", double(spec.max_steps), "steps", &dir.log());
        const double t0 = wall_seconds();
        Simulation sim = generate_sample(spec, rep, [&](const Simulation&, int64_t k, int64_t) {
            char detail[200];
            std::snprintf(detail, sizeof detail,
                          "%g%% of grains below %.3g m/s (settled below %.3g), fastest %.3g m/s, "
                          "wall stress %.4g..%.4g N/m",
                          100 * spec.settle_fraction, rep.settle_speed, spec.settle_speed,
                          rep.max_speed, rep.wall_stress_min, rep.wall_stress_max);
            prog.update(double(k), detail);
        });
        prog.finish();
        summary.wall_time("generate", wall_seconds() - t0);
        summary.set("grains", rep.grains);
        summary.set("circles", rep.circles);
        summary.set("membrane_grains", rep.membrane_grains);
        summary.set("membrane_contacts_installed_stress_free", rep.membrane_contacts_installed);
        summary.set("generation_steps", rep.steps);
        summary.set("placement_box_growths", rep.placement_box_growths);
        // The values used: a sample.preset fills these where the INI left the defaults, so the
        // config section alone would show the defaults.
        summary.set("generation_stress_N_per_m", spec.target_stress);
        summary.set("generation_friction", spec.friction_generation);
        summary.set("generation_rolling", spec.rolling_generation);
        summary.set("settled", rep.settled);
        summary.set("settle_max_speed_m_per_s", rep.max_speed);
        summary.set("settle_quantile_speed_m_per_s", rep.settle_speed);
        summary.set("box_m", {rep.box_width, rep.box_height});
        summary.set("F0_N", rep.F0);
        summary.set("F0_measured_N", rep.F0_measured);
        summary.set("U0_m", rep.U0);
        summary.set("Uy_m", rep.Uy);
        summary.set("Fy_N", rep.Fy);
        summary.set("FN_N", rep.FN);
        summary.set("packing_fraction_measurement_circles", rep.packing_fraction);
        summary.set("packing_fraction_std", rep.packing_fraction_std);
        summary.set("measurement_circle_diameter_m", rep.measurement_diameter);
        summary.set("packing_fraction_box", rep.box_packing_fraction);
        summary.set("void_ratio", (1 - rep.packing_fraction) / rep.packing_fraction);
        summary.set("template_shape_error_max", rep.max_template_shape_error);
        summary.set("template_area_error_mean", rep.mean_template_area_error);
        summary.set("target_packing_fraction", spec.target_packing);
        char line[512];
        std::snprintf(line, sizeof line,
                      "generated %d grains (%d circles), %d membrane grains, %lld steps, "
                      "settled=%d; F_0 = %.4g N, U_0 = %.4g m, f = %.4f +- %.4f",
                      rep.grains, rep.circles, rep.membrane_grains, (long long)rep.steps,
                      int(rep.settled), rep.F0, rep.U0, rep.packing_fraction,
                      rep.packing_fraction_std);
        dir.log().line(line);
        std::fprintf(stderr, "%s\n", line);
        io::write_snapshot(sim, dir.file("sample.h5"));
        io::XdmfSeries series(dir.path());
        series.add(sim, "sample.h5");
        write_grain_picture(dir, sim, "sample");
        return sim;
    };

    if (mode == "generate") {
        generate();
        summary.wall_time("total", wall_seconds() - t_start);
        summary.write(dir);
        return 0;
    }

    // --- shear ---
    const std::string couple_restart = opts.get_text("couple.restart");
    Simulation sim = !couple_restart.empty() ? io::read_snapshot(couple_restart)
                     : !restart.empty() ? io::read_snapshot(restart)
                     : !opts.get_text("run.input").empty()
                         ? io::read_snapshot(opts.get_text("run.input"))
                         : generate();
    if (restart.empty() && couple_restart.empty()) {
        // Keys set by hand override the sample's stored timestep and damping.
        Parameters p = sim.parameters();
        if (opts.source("dem.dt") != "default" || p.dt == 0)
            p.dt = opts.get_real("dem.dt");
        if (opts.source("dem.damping") != "default")
            p.local_damping = opts.get_real("dem.damping");
        // A run from a generated sample takes the option (the generation has no window
        // friction); a restart continues with the value its snapshot stored.
        p.window_friction = opts.get_real("dem.window_friction");
        p.membrane_relative = opts.get_text("dem.membrane_reference") == "sample";
        // The sample's law unless set by hand (as apply_set_contact_keys does for the rest).
        if (opts.source("dem.membrane_grain_contact") != "default") {
            const bool set = opts.get_text("dem.membrane_grain_contact") == "grain";
            if (set != p.membrane_grain_plastic)
                dir.log().line(
                    "dem.membrane_grain_contact = " + opts.get_text("dem.membrane_grain_contact") +
                    " (set) replaces the sample's");
            p.membrane_grain_plastic = set;
        }
        apply_set_contact_keys(opts, p, opts.get_text("run.input"), dir.log());
        sim.set_parameters(p);
    }
    sim.on_bond_break([&](const std::string& m) { dir.log().line(m); });
    int32_t plate = -1;
    // The plate of a continued run: the prescribed wall that pushes up (+y). A side wall kept
    // from generation is prescribed too, but pushes along x.
    for (size_t w = 0; w < sim.walls().size(); ++w)
        if (sim.walls()[w].mode == WallMode::Prescribed && sim.walls()[w].inward_normal.y() > 0.5)
            plate = int32_t(w);
    if (plate < 0)
        plate = add_push_plate(sim, opts.get_real("shear.plate_x_min"),
                               opts.get_real("shear.plate_x_max"),
                               opts.get_real("shear.plate_speed"),
                               opts.get_real("shear.plate_tilt"));
    const double d_mean = mean_diameter(sim);
    const double speed = opts.get_real("shear.plate_speed");
    const double hold_until = opts.get_real("shear.hold_time");
    // At rest until the hold is over (held state: velocity 0), then at the plate speed.
    auto set_plate_velocity = [&] {
        sim.walls()[size_t(plate)].velocity = {0, sim.time() + 0.5 * sim.dt() < hold_until ? 0 : speed};
    };
    set_plate_velocity();
    // Displacement counts from where the plate was placed: a run continued from a snapshot
    // shears what is left of shear.displacement, and its columns go on from the snapshot's.
    const double y_plate0 = sim.walls()[size_t(plate)].a_placed.y();
    const double travelled = sim.walls()[size_t(plate)].a.y() - y_plate0;              // m
    const double to_travel = opts.get_real("shear.displacement") * d_mean - travelled; // m
    if (!restart.empty())
        dir.log().line("continued from " + restart + ": the plate has moved " +
                       std::to_string(travelled / d_mean) + " d of shear.displacement = " +
                       std::to_string(opts.get_real("shear.displacement")) + " d");
    int64_t total = opts.get_integer("shear.max_steps");
    if (total == 0)
        total = int64_t(std::ceil(std::max(0.0, to_travel) / (speed * sim.dt()) +
                                  std::max(0.0, hold_until - sim.time()) / sim.dt()));
    const int64_t snap_every = opts.get_integer("output.snapshot_every") > 0
                                   ? opts.get_integer("output.snapshot_every")
                                   : std::max<int64_t>(1, total / 10);
    const int64_t row_every = opts.get_integer("output.series_every") > 0
                                  ? opts.get_integer("output.series_every")
                                  : std::max<int64_t>(1, total / 1000);
    dir.log().line("shear: " + std::to_string(total) + " steps of " + std::to_string(sim.dt()) +
                   " s, plate at " + std::to_string(speed) + " m/s, mean d " +
                   std::to_string(d_mean) + " m");
    std::ostringstream series_csv;
    // The last four columns are the y-forces on the grains (N, at the DEM's thickness) that
    // balance the plate's push: the plate's own, the membrane constraint's (its mean since the
    // row before: it flickers step to step with the grains' velocities), the other walls'
    // (D's side wall) and the liquid's. Their sum is the rate of change of the grains' momentum,
    // nearly zero in this quasi-static push (docs/paper-cases.md, "What holds the sample").
    series_csv << "step,time_s,plate_displacement_m,plate_displacement_d,plate_stress_N_per_m,"
                  "kinetic_energy_J,contacts,max_speed_m_per_s,broken_bonds,plate_fy_N,"
                  "membrane_fy_N,other_walls_fy_N,liquid_fy_N\n";
    io::XdmfSeries xdmf(dir.path());
    Progress prog("shear", double(total), "steps", &dir.log());
    const double t0 = wall_seconds();
    const int64_t first = sim.step_count();
    Vec2 membrane_impulse_at_row = sim.membrane_impulse();
    double time_at_row = sim.time();
    auto write_row = [&] {
        const double disp = sim.walls()[size_t(plate)].a.y() - y_plate0;
        double other_walls_fy = 0, liquid_fy = 0;
        for (size_t w = 0; w < sim.walls().size(); ++w)
            if (int32_t(w) != plate)
                other_walls_fy -= sim.walls()[w].contact_force.y();
        for (const Vec2& f : sim.external_force())
            liquid_fy += f.y();
        const double span = sim.time() - time_at_row;
        const double membrane_fy =
            span > 0 ? (sim.membrane_impulse().y() - membrane_impulse_at_row.y()) / span
                     : sim.membrane_reaction().y();
        membrane_impulse_at_row = sim.membrane_impulse();
        time_at_row = sim.time();
        series_csv << sim.step_count() << "," << sim.time() << "," << disp << ","
                   << disp / d_mean << "," << plate_stress(sim, plate) << ","
                   << sim.energy().kinetic << "," << sim.contacts().size() << ","
                   << sim.max_speed() << "," << sim.broken_bond_count() << ","
                   << -sim.walls()[size_t(plate)].contact_force.y() << "," << membrane_fy << ","
                   << other_walls_fy << "," << liquid_fy << "\n";
    };
    auto write_snapshot = [&] {
        char name[64];
        std::snprintf(name, sizeof name, "snapshot_%09lld.h5", (long long)sim.step_count());
        sim.advance(0);
        io::write_snapshot(sim, dir.file(name));
        xdmf.add(sim, name);
        dir.write_text("timeseries.csv", series_csv.str());
    };
    if (!opts.get_text("couple.prefix").empty()) {
        // Coupled: mush-couple sets the pace (n_sub DEM steps per coupling step) and supplies
        // the liquid's force on every body; outputs as in a standalone shear, in coupling steps.
        const long n_sub = opts.get_integer("couple.substeps");
        const long rows = std::max<long>(1, long(row_every / n_sub));
        const long snaps = std::max<long>(1, long(snap_every / n_sub));
        CoupledModeHooks hooks;
        hooks.after_step = [&](long k) {
            set_plate_velocity();
            if (k % rows == 0)
                write_row();
            if (k % snaps == 0)
                write_snapshot();
        };
        hooks.checkpoint = [&](long k) {
            io::write_snapshot(sim, exchange::checkpoint_path(opts.get_text("couple.checkpoint_dir"), k));
        };
        const long done = run_coupled(sim, opts.get_text("couple.prefix"),
                                      opts.get_real("couple.timeout_s"), n_sub, hooks,
                                      opts.get_real("couple.startup_timeout_s"));
        total = sim.step_count() - first;
        summary.set("coupling_steps", done);
        write_row();
        write_snapshot();
    }
    // Rows and snapshots fall on multiples of the step count, so a continued run's land on the
    // steps of the run it continues.
    for (int64_t k = 1; opts.get_text("couple.prefix").empty() && k <= total; ++k) {
        sim.step();
        set_plate_velocity();
        const int64_t step = sim.step_count();
        if (step % row_every == 0 || k == total) {
            write_row();
            prog.update(double(k));
        }
        if (step % snap_every == 0 || k == total) {
            char name[64];
            std::snprintf(name, sizeof name, "snapshot_%09lld.h5", (long long)sim.step_count());
            sim.advance(0);
            io::write_snapshot(sim, dir.file(name));
            xdmf.add(sim, name);
            dir.write_text("timeseries.csv", series_csv.str());
        }
    }
    prog.finish();
    const double wall = wall_seconds() - t0;
    summary.wall_time("shear", wall);
    summary.set("shear_steps", sim.step_count() - first);
    summary.set("grains", sim.bodies().size());
    summary.set("particle_steps_per_s", double(sim.bodies().size()) * double(total) / wall);
    summary.set("plate_displacement_m", sim.walls()[size_t(plate)].a.y() - y_plate0);
    summary.set("plate_stress_N_per_m", plate_stress(sim, plate));
    summary.set("broken_bonds", sim.broken_bond_count());
    summary.set("dt_s", sim.dt());
    summary.set("mean_diameter_m", d_mean);
    // The plastic law's yield and the membrane's constraint force this shear ran with.
    const Parameters& ran = sim.parameters();
    summary.set("yield_force_N", ran.contact.kn_elastic * ran.contact.yield_overlap);
    summary.set("membrane_force_N", ran.membrane_force);
    gnuplot(dir, "plate_stress.gp",
            "set terminal pngcairo size 900,600\nset output 'plate_stress.png'\nset datafile "
            "separator ','\nset xlabel 'plate displacement / mean d'\nset ylabel 'plate stress "
            "(N/m)'\nplot 'timeseries.csv' using 4:5 skip 1 with lines title 'push plate'\n");
    write_grain_picture(dir, sim, "final");
    summary.wall_time("total", wall_seconds() - t_start);
    summary.write(dir);
    return 0;
}

} // namespace mush::dem::app

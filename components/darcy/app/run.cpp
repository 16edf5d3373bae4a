#include "app/run.hpp"

#include "app/options.hpp"
#include "app/output.hpp"
#include "common/error.hpp"
#include "common/h5io.hpp"
#include "common/progress.hpp"
#include "common/run_directory.hpp"
#include "common/validation.hpp"
#include "coupling/coupled_mode.hpp"
#include "darcy/disk_fraction.hpp"
#include "darcy/solver.hpp"
#include "exchange/endpoint.hpp"
#include "validation/register.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <numbers>
#include <sstream>

namespace mush::darcy::app {

using exchange::NodeKind;

namespace {

struct Geometry {
    std::vector<NodeKind> kind;
    std::vector<double> eps, us;
};

Geometry build_geometry(const Options& o, const Solver& s) {
    const size_t nx = s.nx(), ny = s.ny(), n = nx * ny;
    const auto& p = s.parameters();
    const double dx = p.dx;
    Geometry g{std::vector<NodeKind>(n, NodeKind::Liquid), std::vector<double>(n, 0.0),
               std::vector<double>(2 * n, 0.0)};
    const std::string c = o.get_text("run.case");
    if (c == "cylinder" || c == "moving_disk")
        throw InputError("run.case = " + c +
                         " is a mush-lbm case (a wake or a single disk in "
                         "free liquid); a Darcy liquid offers no resistance there. mush-darcy "
                         "runs channel and disk_array");
    const double u_in = o.get_real("channel.inlet_velocity");
    if (u_in != 0.0) { // a parabolic inflow through the west column of moving-wall nodes
        const double H = ny * dx;
        for (size_t y = 0; y < ny; ++y) {
            const double yy = (y + 0.5) * dx;
            g.kind[y * nx] = NodeKind::MovingWall;
            g.us[2 * y * nx] = 4.0 * u_in * yy * (H - yy) / (H * H);
        }
    }
    if (o.get_real("channel.lid_velocity") != 0.0)
        for (size_t x = 0; x < nx; ++x) {
            g.kind[(ny - 1) * nx + x] = NodeKind::MovingWall;
            g.us[2 * ((ny - 1) * nx + x)] = o.get_real("channel.lid_velocity");
        }
    if (c == "disk_array") {
        if (o.get_text("disks.source") == "formula") {
            const long k = o.get_integer("disks.per_side");
            const double phi = o.get_real("disks.solid_fraction");
            const double cell_x = nx * dx / k, cell_y = ny * dx / k;
            const double r = std::sqrt(phi * cell_x * cell_y / std::numbers::pi);
            for (long j = 0; j < k; ++j)
                for (long i = 0; i < k; ++i)
                    add_disk_fraction((i + 0.5) * cell_x, (j + 0.5) * cell_y, r, nx, ny, dx,
                                      p.edges[0] == Edge::Periodic, p.edges[2] == Edge::Periodic,
                                      g.eps);
        } else {
            const std::string file = o.get_text("disks.file");
            if (file.empty())
                throw InputError("disks.source = hdf5 needs disks.file (an HDF5 file holding "
                                 "the solid fraction [ny, nx])");
            h5::Handle f = h5::open_file(file);
            std::vector<hsize_t> shape;
            auto eps = h5::read<double>(f, o.get_text("disks.dataset"), &shape, 2);
            if (shape[0] != ny || shape[1] != nx)
                throw InputError("disks.file " + file + ": dataset " + o.get_text("disks.dataset") +
                                 " is " + std::to_string(shape[0]) + " x " +
                                 std::to_string(shape[1]) + "; lbm.ny x lbm.nx is " +
                                 std::to_string(ny) + " x " + std::to_string(nx));
            for (size_t m = 0; m < n; ++m)
                if (!(eps[m] >= 0 && eps[m] <= 1))
                    throw InputError("disks.file " + file + ": solid fraction " +
                                     std::to_string(eps[m]) + " at node (" +
                                     std::to_string(m % nx) + ", " + std::to_string(m / nx) +
                                     ") is outside [0, 1]");
            g.eps = std::move(eps);
        }
        for (size_t m = 0; m < n; ++m)
            if (g.eps[m] > 0 && g.kind[m] == NodeKind::Liquid)
                g.kind[m] = NodeKind::PartiallySaturated;
    }
    return g;
}

void write_series_plot(const RunDirectory& dir) {
    const std::string gp = "set terminal pngcairo size 900,600\n"
                           "set output 'series.png'\n"
                           "set multiplot layout 2,1\n"
                           "set xlabel 'time (s)'\n"
                           "set ylabel 'force on solid (N)'\n"
                           "plot 'series.dat' using 1:2 with lines title 'F_x', "
                           "'' using 1:3 with lines title 'F_y'\n"
                           "set ylabel 'pressure change (Pa)'\n"
                           "plot 'series.dat' using 1:4 with lines title 'mean dp', "
                           "'' using 1:5 with lines title 'max |dp|'\n"
                           "unset multiplot\n";
    dir.write_text("series.gp", gp);
    const std::string cmd = "cd '" + dir.path().string() + "' && gnuplot series.gp 2>/dev/null";
    if (std::system(cmd.c_str()) != 0)
        throw RuntimeFailure("gnuplot failed to draw series.png in " + dir.path().string());
}

} // namespace

int validate_command(int argc, char** argv) {
    validation::Registry registry;
    register_validation(registry);
    return validation::command(registry, {argv, argv + argc}, "mush-darcy");
}

int run_command(int argc, char** argv) {
    Options o = declare();
    if (!o.parse(argc, argv))
        return 0;
    const double t_start = wall_seconds();
    const bool coupled = !o.get_text("couple.prefix").empty();
    RunDirectory dir(o.get_text("out"));
    Log& log = dir.log();
    log.line(std::string("mush-darcy ") + (coupled
                                               ? "in the LBM role of a coupled run"
                                               : "standalone run, case " + o.get_text("run.case")));
    dir.write_text("config.ini", o.to_ini());
    for (const auto& k : unused_lbm_keys(o))
        log.line("note: " + k + " = " + o.source(k) +
                 " is a mush-lbm key with no meaning for a "
                 "Darcy liquid; ignored");
    Solver s(parameters(o, log));
    {
        const auto& p = s.parameters();
        std::ostringstream d;
        d << "lattice " << p.nx << " x " << p.ny << ", dx " << p.dx << " m, dt " << p.dt
          << " s, mu " << p.viscosity << " Pa s, rho0 " << p.rho0 << " kg/m^3, thickness "
          << p.thickness << " m; permeability: " << p.permeability.describe()
          << "; liquid bulk modulus ";
        if (p.bulk_modulus > 0)
            d << p.bulk_modulus << " Pa";
        else
            d << "infinite";
        d << "; pure liquid permeability ";
        if (p.liquid_permeability > 0)
            d << p.liquid_permeability << " m^2";
        else
            d << "infinite";
        log.line(d.str());
    }
    const std::string restart = coupled ? o.get_text("couple.restart") : o.get_text("run.restart");
    Geometry g;
    if (!coupled) {
        g = build_geometry(o, s);
        s.set_node_kind(g.kind);
        s.set_solid(g.eps, g.us);
        s.initialise_pressure(std::vector<double>(s.nodes(), 0.0));
    }
    if (!restart.empty()) {
        s.read_checkpoint(restart);
        log.line("continued from " + restart + " at step " + std::to_string(s.step_count()));
    }

    FieldWriter writer(dir.path());
    const long steps = o.get_integer("run.steps");
    const long every = o.get_integer("run.output_every");
    const long ckpt = o.get_integer("run.checkpoint_every");
    std::ostringstream series;
    series << "# time_s force_on_solid_x_N force_on_solid_y_N mean_dp_Pa max_abs_dp_Pa "
              "unknowns cg_iterations\n";
    std::array<double, 4> last{};
    double solve_s = 0;
    auto record = [&] {
        s.check_health();
        const auto f = s.total_hydro_force();
        const auto dp = s.pressure_change();
        double mean = 0, amax = 0;
        size_t count = 0;
        for (size_t m = 0; m < s.nodes(); ++m)
            if (s.is_liquid(m)) {
                mean += dp[m];
                amax = std::max(amax, std::abs(dp[m]));
                ++count;
            }
        mean /= double(std::max<size_t>(count, 1));
        series.precision(10);
        series << s.time() << " " << f[0] << " " << f[1] << " " << mean << " " << amax << " "
               << s.unknowns() << " " << s.last_iterations() << "\n";
        writer.write(s);
        dir.write_text("series.dat", series.str());
        last = {f[0], f[1], mean, amax};
    };
    const long first = s.step_count();
    const double t_loop = wall_seconds();
    if (coupled) {
        // the coupler sends the solid each step; fields every run.output_every coupling steps
        CoupledModeHooks hooks;
        hooks.after_step = [&](long k) {
            if (k % every == 0)
                record();
        };
        hooks.checkpoint = [&](long k) {
            s.write_checkpoint(exchange::checkpoint_path(o.get_text("couple.checkpoint_dir"), k));
        };
        run_coupled(s, o.get_text("couple.prefix"), o.get_real("couple.timeout_s"), hooks,
                    o.get_real("couple.startup_timeout_s"));
        record();
    } else {
        record();
        Progress progress("darcy", static_cast<double>(steps), "steps", &log);
        for (long k = 1; k <= steps; ++k) {
            const double t0 = wall_seconds();
            s.step();
            solve_s += wall_seconds() - t0;
            if (k % every == 0 || k == steps) {
                record();
                progress.update(static_cast<double>(k));
            }
            if (ckpt > 0 && k % ckpt == 0)
                s.write_checkpoint(dir.file("checkpoint.h5").string());
        }
        progress.finish();
    }
    const double loop_s = wall_seconds() - t_loop;
    s.write_checkpoint(dir.file("checkpoint.h5").string());
    write_series_plot(dir);

    Summary sum;
    sum.program("mush-darcy");
    sum.config(o.to_json());
    sum.set("mode", coupled ? std::string("coupled") : o.get_text("run.case"));
    sum.set("nx", s.nx());
    sum.set("ny", s.ny());
    sum.set("steps", s.step_count() - first);
    sum.set("simulated_time_s", s.time());
    sum.set("liquid_nodes", s.active_nodes());
    sum.set("unknowns_last_step", s.unknowns());
    sum.set("bulk_modulus_Pa", s.parameters().bulk_modulus);
    sum.set("permeability_model", s.parameters().permeability.describe());
    sum.set("force_on_solid_x_N", last[0]);
    sum.set("force_on_solid_y_N", last[1]);
    sum.set("mean_pressure_change_Pa", last[2]);
    sum.set("max_abs_pressure_change_Pa", last[3]);
    const auto lost = s.force_on_pure_liquid();
    sum.set("force_on_pure_liquid_x_N", lost[0]);
    sum.set("force_on_pure_liquid_y_N", lost[1]);
    sum.set("steps_per_s", loop_s > 0 ? double(s.step_count() - first) / loop_s : 0.0);
    sum.wall_time("steps", loop_s);
    if (!coupled)
        sum.wall_time("solve", solve_s);
    sum.wall_time("total", wall_seconds() - t_start);
    sum.write(dir);
    log.line("done: " + std::to_string(s.step_count() - first) + " steps in " +
             std::to_string(loop_s) + " s");
    return 0;
}

} // namespace mush::darcy::app

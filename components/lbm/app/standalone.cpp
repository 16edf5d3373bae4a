#include "app/standalone.hpp"

#include "app/output.hpp"
#include "common/error.hpp"
#include "common/h5io.hpp"
#include "common/options.hpp"
#include "common/progress.hpp"
#include "common/run_directory.hpp"
#include "common/threads.hpp"
#include "common/validation.hpp"
#include "coupling/coupled_mode.hpp"
#include "exchange/endpoint.hpp"
#include "lbm/geometry/disk.hpp"
#include "lbm/solver.hpp"
#include "validation/register.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <numbers>
#include <sstream>

namespace mush::lbm::app {

using exchange::NodeKind;

namespace {

Options declare() {
    Options o("mush-lbm",
              "Standalone D2Q9 lattice Boltzmann runs of the liquid (partially saturated cells).\n"
              "  mush-lbm [config.ini...] [--section.key=value...] --out=DIR\n"
              "  mush-lbm validate [case...] [--exact]");
    o.text("out", "lbm-run", "run directory (created)");
    exchange::declare_coupling_options(o);
    // liquid and lattice (defaults: the paper's simulation B, Table 4)
    o.integer("lbm.nx", 200, "1", "nodes along x", 2, 100000)
        .integer("lbm.ny", 100, "1", "nodes along y", 2, 100000)
        .real("lbm.dx", 40e-6, "m", "lattice spacing", 0, 1, true)
        .real("lbm.dt", 6.66e-4, "s", "time step", 0, 1e6, true)
        .real("lbm.rho0", 2948, "kg/m^3", "liquid density rho_0 (Eq. 10)", 0, 1e6, true)
        .real("lbm.viscosity", 1.99e-3, "Pa s", "dynamic viscosity", 0, 1e6, true)
        .real("lbm.thickness", 180e-6, "m", "out-of-plane thickness t (forces per node for it)", 0,
              1e3, true)
        .text("lbm.collision", "trt", "collision operator", {"bgk", "trt", "mrt"})
        .real("lbm.trt_magic", 3.0 / 16.0, "1",
              "TRT magic parameter Lambda (MRT: sets the flux moments' rate the same way)", 0, 10,
              true)
        .real("lbm.mrt_s_e", 1.64, "1/step",
              "MRT rate of the energy moment e (bulk viscosity c_s^2 (1/s_e - 1/2))", 0, 2, true)
        .real("lbm.mrt_s_eps", 1.54, "1/step", "MRT rate of the energy-square moment eps", 0, 2,
              true)
        .flag("lbm.incompressible", false,
              "He & Luo incompressible equilibrium (stress independent of the density level)")
        .text("lbm.psm_weighting", "noble-torczynski", "PSM weighting B(eps, tau)",
              {"noble-torczynski", "eps"})
        .text("lbm.solid_operator", "original", "PSM solid collision operator",
              {"original", "superposition", "modified"})
        .text("lbm.edge_west", "wall", "west edge",
              {"wall", "periodic", "outflow", "zou-he-pressure", "zou-he-velocity"})
        .text("lbm.edge_east", "wall", "east edge",
              {"wall", "periodic", "outflow", "zou-he-pressure", "zou-he-velocity"})
        .text("lbm.edge_south", "wall", "south edge",
              {"wall", "periodic", "outflow", "zou-he-pressure", "zou-he-velocity"})
        .text("lbm.edge_north", "wall", "north edge",
              {"wall", "periodic", "outflow", "zou-he-pressure", "zou-he-velocity"})
        .real("lbm.edge_west_value", 0, "Pa or m/s",
              "Zou-He west edge: pressure change (Pa) or normal velocity along +x (m/s)")
        .real("lbm.edge_east_value", 0, "Pa or m/s",
              "Zou-He east edge: pressure change (Pa) or normal velocity along +x (m/s)")
        .real("lbm.edge_south_value", 0, "Pa or m/s",
              "Zou-He south edge: pressure change (Pa) or normal velocity along +y (m/s)")
        .real("lbm.edge_north_value", 0, "Pa or m/s",
              "Zou-He north edge: pressure change (Pa, e.g. 0 for a drained top) or normal "
              "velocity along +y (m/s)")
        .real("lbm.body_ax", 0, "m/s^2", "body acceleration on the liquid, x")
        .real("lbm.body_ay", 0, "m/s^2", "body acceleration on the liquid, y")
        .real("lbm.hele_shaw_gap", 0, "m",
              "cell gap h: through-thickness wall friction -12 mu u / h^2 on the liquid "
              "(Hele-Shaw; 0: off)",
              0, 1e3)
        .text("lbm.node_conversion", "conserve-mass",
              "liquid mass of a node that the solid zone or a fixed wall uncovers or covers "
              "during the run: conserve-mass (taken from / given to all liquid nodes: a closed "
              "sample that dilates sucks) or neighbour-density (new mass, lost mass)",
              {"conserve-mass", "neighbour-density"});
    o.text("run.case", "channel", "what to simulate",
           {"channel", "cylinder", "disk_array", "moving_disk"})
        .integer("run.steps", 1000, "1", "time steps", 0, 1000000000)
        .integer("run.output_every", 100, "1", "steps between field outputs and health checks", 1,
                 1000000000)
        .integer("run.checkpoint_every", 0, "1", "steps between checkpoints (0: only at the end)",
                 0, 1000000000)
        .text("run.restart", "", "checkpoint file to continue from (empty: start at rest)");
    declare_threads(o);
    o.real("channel.inlet_velocity", 0, "m/s",
           "peak of a parabolic velocity inlet on the west edge column (0: none, use body force)")
        .real("channel.lid_velocity", 0, "m/s", "north wall row sliding at this speed (Couette)");
    o.real("cylinder.x", 0.2e-3, "m", "cylinder centre x (from the west edge)")
        .real("cylinder.y", 0.2e-3, "m", "cylinder centre y")
        .real("cylinder.radius", 0.05e-3, "m", "cylinder radius", 0, 1e3, true)
        .text("cylinder.representation", "psm", "cylinder as PSM disk or bounce-back nodes",
              {"psm", "bounce-back"});
    o.text("disks.source", "formula", "solid fraction of the disk array", {"formula", "hdf5"})
        .real("disks.solid_fraction", 0.3, "1", "formula: area fraction of disks", 0, 0.78)
        .integer("disks.per_side", 1, "1", "formula: disks per side of the square array", 1,
                 10000)
        .text("disks.file", "", "hdf5: file holding the solid fraction [ny, nx]")
        .text("disks.dataset", "solid_fraction", "hdf5: dataset name");
    o.real("moving_disk.radius", 0.4e-3, "m", "disk radius", 0, 1e3, true)
        .real("moving_disk.vx", 1e-5, "m/s", "disk velocity x")
        .real("moving_disk.vy", 0, "m/s", "disk velocity y");
    return o;
}

SolverParameters parameters(const Options& o, Log& log) {
    SolverParameters p;
    p.nx = static_cast<size_t>(o.get_integer("lbm.nx"));
    p.ny = static_cast<size_t>(o.get_integer("lbm.ny"));
    p.dx = o.get_real("lbm.dx");
    p.dt = o.get_real("lbm.dt");
    p.rho0 = o.get_real("lbm.rho0");
    p.viscosity = o.get_real("lbm.viscosity");
    p.thickness = o.get_real("lbm.thickness");
    p.collision = parse_collision(o.get_text("lbm.collision"));
    p.trt_magic = o.get_real("lbm.trt_magic");
    p.mrt_s_e = o.get_real("lbm.mrt_s_e");
    p.mrt_s_eps = o.get_real("lbm.mrt_s_eps");
    p.incompressible = o.get_flag("lbm.incompressible");
    p.psm_weighting = parse_psm_weighting(o.get_text("lbm.psm_weighting"));
    p.solid_operator = parse_solid_operator(o.get_text("lbm.solid_operator"));
    p.edges = {parse_edge(o.get_text("lbm.edge_west")), parse_edge(o.get_text("lbm.edge_east")),
               parse_edge(o.get_text("lbm.edge_south")), parse_edge(o.get_text("lbm.edge_north"))};
    p.body_acceleration = {o.get_real("lbm.body_ax"), o.get_real("lbm.body_ay")};
    p.hele_shaw_gap = o.get_real("lbm.hele_shaw_gap");
    p.conserve_mass_on_conversion = o.get_text("lbm.node_conversion") == "conserve-mass";
    p.edge_value = {o.get_real("lbm.edge_west_value"), o.get_real("lbm.edge_east_value"),
                    o.get_real("lbm.edge_south_value"), o.get_real("lbm.edge_north_value")};
    p.warn = [&log](const std::string& m) {
        std::fprintf(stderr, "mush-lbm: %s\n", m.c_str());
        log.line(m);
    };
    return p;
}

struct Geometry {
    std::vector<NodeKind> kind;
    std::vector<double> eps, us;
    std::vector<size_t> body; // nodes whose force is the "solid" total
};

Geometry build_geometry(const Options& o, const Solver& s) {
    const size_t nx = s.nx(), ny = s.ny(), n = nx * ny;
    const double dx = s.units().dx;
    const auto& p = s.parameters();
    Geometry g{std::vector<NodeKind>(n, NodeKind::Liquid), std::vector<double>(n, 0.0),
               std::vector<double>(2 * n, 0.0), {}};
    const std::string c = o.get_text("run.case");
    const double u_in = o.get_real("channel.inlet_velocity");
    if (u_in != 0.0) {
        // a parabolic velocity inlet in the west column (moving bounce-back), the rest liquid
        const double H = ny * dx;
        for (size_t y = 0; y < ny; ++y) {
            const double yy = (y + 0.5) * dx;
            g.kind[y * nx] = NodeKind::MovingWall;
            g.us[2 * y * nx] = 4.0 * u_in * yy * (H - yy) / (H * H);
        }
    }
    const double lid = o.get_real("channel.lid_velocity");
    if (lid != 0.0)
        for (size_t x = 0; x < nx; ++x) {
            g.kind[(ny - 1) * nx + x] = NodeKind::MovingWall;
            g.us[2 * ((ny - 1) * nx + x)] = lid;
        }
    if (c == "cylinder") {
        const Disk d{o.get_real("cylinder.x"), o.get_real("cylinder.y"),
                     o.get_real("cylinder.radius"), 0, 0, 0};
        if (o.get_text("cylinder.representation") == "psm") {
            add_disk(d, nx, ny, dx, false, false, g.eps, g.us);
            for (size_t m = 0; m < n; ++m)
                if (g.eps[m] > 0)
                    g.body.push_back(m);
        } else {
            g.body = nodes_inside(d, nx, ny, dx);
            for (size_t m : g.body)
                g.kind[m] = NodeKind::FixedWall;
        }
    } else if (c == "disk_array") {
        if (o.get_text("disks.source") == "formula") {
            const long k = o.get_integer("disks.per_side");
            const double phi = o.get_real("disks.solid_fraction");
            const double cell_x = nx * dx / k, cell_y = ny * dx / k;
            const double r = std::sqrt(phi * cell_x * cell_y / std::numbers::pi);
            for (long j = 0; j < k; ++j)
                for (long i = 0; i < k; ++i)
                    add_disk({(i + 0.5) * cell_x, (j + 0.5) * cell_y, r, 0, 0, 0}, nx, ny, dx,
                             p.edges[0] == Edge::Periodic, p.edges[2] == Edge::Periodic, g.eps,
                             g.us);
        } else {
            const std::string file = o.get_text("disks.file");
            if (file.empty())
                throw InputError("disks.source = hdf5 needs disks.file (an HDF5 file holding "
                                 "the solid fraction [ny, nx])");
            h5::Handle f = h5::open_file(file);
            std::vector<hsize_t> shape;
            auto eps = h5::read<double>(f, o.get_text("disks.dataset"), &shape, 2);
            if (shape[0] != ny || shape[1] != nx)
                throw InputError("disks.file " + file + ": dataset " +
                                 o.get_text("disks.dataset") + " is " + std::to_string(shape[0]) +
                                 " x " + std::to_string(shape[1]) + "; lbm.ny x lbm.nx is " +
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
            if (g.eps[m] > 0)
                g.body.push_back(m);
    }
    return g;
}

void write_series_plot(const RunDirectory& dir) {
    const std::string gp = "set terminal pngcairo size 900,600\n"
                           "set output 'series.png'\n"
                           "set multiplot layout 2,1\n"
                           "set xlabel 'time (s)'\n"
                           "set ylabel 'force on solid (N)'\n"
                           "plot 'series.dat' using 1:4 with lines title 'F_x', "
                           "'' using 1:5 with lines title 'F_y'\n"
                           "set ylabel 'pressure change (Pa)'\n"
                           "plot 'series.dat' using 1:6 with lines title 'mean dp', "
                           "'' using 1:7 with lines title 'max |dp|'\n"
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
    return validation::command(registry, {argv, argv + argc}, "mush-lbm");
}

int standalone_command(int argc, char** argv) {
    Options o = declare();
    if (!o.parse(argc, argv))
        return 0;
    apply_threads(o);
    const double t_start = wall_seconds();
    RunDirectory dir(o.get_text("out"));
    Log& log = dir.log();
    log.line("mush-lbm standalone run, case " + o.get_text("run.case"));
    dir.write_text("config.ini", o.to_ini());
    Solver s(parameters(o, log));
    log.line(s.units().describe());
    Geometry g = build_geometry(o, s);
    const std::string c = o.get_text("run.case");
    const bool moving = c == "moving_disk";
    const Disk moving_disk0{0.5 * s.nx() * s.units().dx, 0.5 * s.ny() * s.units().dx,
                            o.get_real("moving_disk.radius"), o.get_real("moving_disk.vx"),
                            o.get_real("moving_disk.vy"), 0};
    auto place_moving = [&](double t) {
        std::fill(g.eps.begin(), g.eps.end(), 0.0);
        std::fill(g.us.begin(), g.us.end(), 0.0);
        Disk d = moving_disk0;
        d.x += d.vx * t;
        d.y += d.vy * t;
        const auto& p = s.parameters();
        add_disk(d, s.nx(), s.ny(), s.units().dx, p.edges[0] == Edge::Periodic,
                 p.edges[2] == Edge::Periodic, g.eps, g.us);
        s.set_solid(g.eps, g.us);
    };
    s.set_solid(g.eps, g.us);
    s.set_node_kind(g.kind);
    const bool coupled = !o.get_text("couple.prefix").empty();
    const std::string restart =
        coupled ? o.get_text("couple.restart") : o.get_text("run.restart");
    if (!restart.empty()) {
        s.read_checkpoint(restart);
        log.line("continued from " + restart + " at step " + std::to_string(s.step_count()));
    } else if (o.get_real("channel.inlet_velocity") != 0.0) {
        // start from the inflow profile everywhere (faster to a steady state)
        std::vector<double> rho(s.nodes(), s.units().rho0), vel(2 * s.nodes(), 0.0);
        for (size_t m = 0; m < s.nodes(); ++m)
            if (g.kind[m] == NodeKind::Liquid && g.eps[m] == 0.0)
                vel[2 * m] = g.us[2 * ((m / s.nx()) * s.nx())];
        s.initialise(rho, vel);
    }

    FieldWriter writer(dir.path());
    const long steps = o.get_integer("run.steps");
    const long every = o.get_integer("run.output_every");
    const long ckpt = o.get_integer("run.checkpoint_every");
    std::ostringstream series;
    series << "# time_s total_mass_kg max_speed_m_s force_x_N force_y_N mean_dp_Pa max_abs_dp_Pa\n";
    auto record = [&] {
        s.check_health();
        const auto f = s.hydro_force();
        double fx = 0, fy = 0;
        for (size_t m : g.body) {
            fx += f[2 * m];
            fy += f[2 * m + 1];
        }
        if (moving || g.body.empty()) {
            const auto t = s.total_hydro_force();
            fx = t[0];
            fy = t[1];
        }
        const auto dp = s.pressure_change();
        double mean = 0, amax = 0;
        size_t count = 0;
        for (size_t m = 0; m < s.nodes(); ++m)
            if (s.is_liquid(m)) {
                mean += dp[m];
                amax = std::max(amax, std::abs(dp[m]));
                ++count;
            }
        mean /= std::max<size_t>(count, 1);
        series.precision(10);
        series << s.time() << " " << s.total_mass() << " " << s.max_speed() << " " << fx << " "
               << fy << " " << mean << " " << amax << "\n";
        writer.write(s);
        dir.write_text("series.dat", series.str());
        return std::array<double, 4>{fx, fy, mean, amax};
    };
    const long first = s.step_count();
    record();
    Progress progress("lbm", static_cast<double>(steps), "steps", &log);
    const double t_loop = wall_seconds();
    std::array<double, 4> last{};
    if (coupled) {
        // Coupled: mush-couple sends the solid (grains, membrane zone, walls, push plate) each
        // step; fields and the series every run.output_every coupling steps, as standalone.
        CoupledModeHooks hooks;
        hooks.after_step = [&](long k) {
            if (k % every == 0)
                last = record();
        };
        hooks.checkpoint = [&](long k) {
            s.write_checkpoint(exchange::checkpoint_path(o.get_text("couple.checkpoint_dir"), k));
        };
        run_coupled(s, o.get_text("couple.prefix"), o.get_real("couple.timeout_s"), hooks,
                    o.get_real("couple.startup_timeout_s"));
        last = record();
    }
    for (long k = 1; !coupled && k <= steps; ++k) {
        if (moving)
            place_moving(s.time());
        s.step();
        if (k % every == 0 || k == steps) {
            last = record();
            progress.update(static_cast<double>(k));
        }
        if (ckpt > 0 && k % ckpt == 0)
            s.write_checkpoint(dir.file("checkpoint.h5"));
    }
    progress.finish();
    const double loop_s = wall_seconds() - t_loop;
    s.write_checkpoint(dir.file("checkpoint.h5"));
    write_series_plot(dir);

    Summary sum;
    sum.program("mush-lbm");
    sum.config(o.to_json());
    sum.set("case", c);
    sum.set("nx", s.nx());
    sum.set("ny", s.ny());
    sum.set("tau", s.tau());
    sum.set("steps", s.step_count() - first);
    sum.set("simulated_time_s", s.time());
    sum.set("liquid_nodes", s.active_nodes());
    sum.set("mlups", loop_s > 0 ? double(s.active_nodes()) * double(s.step_count() - first) / loop_s / 1e6 : 0.0);
    sum.set("max_speed_m_s", s.max_speed());
    sum.set("lattice_mach_max", s.units().lattice_mach(s.max_speed()));
    sum.set("force_on_solid_x_N", last[0]);
    sum.set("force_on_solid_y_N", last[1]);
    sum.set("mean_pressure_change_Pa", last[2]);
    sum.set("max_abs_pressure_change_Pa", last[3]);
    sum.set("total_mass_kg", s.total_mass());
    sum.wall_time("steps", loop_s);
    sum.wall_time("total", wall_seconds() - t_start);
    sum.write(dir);
    log.line("done: " + std::to_string(steps) + " steps in " + std::to_string(loop_s) + " s");
    return 0;
}

} // namespace mush::lbm::app

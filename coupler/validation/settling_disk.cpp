#include "settling_disk.hpp"

#include "common/error.hpp"
#include "common/plot.hpp"
#include "common/run_directory.hpp"
#include "run_support.hpp"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <numbers>
#include <sstream>

namespace fs = std::filesystem;

namespace mush::coupled {

using validation::CaseResult;
using validation::Metric;

namespace {
std::string num(double v) {
    char b[64];
    std::snprintf(b, sizeof b, "%.17g", v);
    return b;
}
} // namespace

CaseResult run_settling_disk(const std::string& dem_exe, const std::string& lbm_exe,
                             const std::string& case_name, const SettlingDiskSettings& s) {
    CaseResult res;
    const fs::path dir = case_directory(case_name);
    const double d = s.diameter, dx = d / s.nodes_per_diameter;
    const double nu = s.viscosity / s.rho0;
    const double u_ref = s.reynolds_ref * nu / d;
    const double g = u_ref * u_ref / (std::numbers::pi * d / 2 * (s.density_ratio - 1));
    const double dt = s.lattice_u_ref * dx / u_ref;
    const double tau = 0.5 + 3 * nu * dt / (dx * dx);
    const int nx = 4 * s.nodes_per_diameter;
    const int ny = int(std::lround(s.height_diameters * s.nodes_per_diameter));
    const double U_expected = 259.5 * nu / d;
    const long steps = long(std::ceil(1.15 * s.travel_diameters * d / U_expected / dt));
    {
        char line[300];
        std::snprintf(line, sizeof line,
                      "d = %d nodes, channel %d x %d nodes (4 d x %.0f d), g = %.4g m/s^2, "
                      "u_ref = %.4g m/s, dt = %.4g s, tau = %.4f, %ld coupling steps",
                      s.nodes_per_diameter, nx, ny, s.height_diameters, g, u_ref, dt, tau, steps);
        res.notes.push_back(line);
    }
    std::ostringstream o;
    o << "# written by the coupled.settling_disk validation case\n[components]\ndem = "
      << executable(dem_exe) << "\nlbm = " << executable(lbm_exe)
      << "\n\n[coupling]\ndt = " << num(dt) << "\nn_sub = 1\nsteps = " << steps
      << "\n# the PSM sees the disk at its full radius\nhydrodynamic_radius = 1\n"
      << "solid_zone_outside_membrane = false\ntimeout_s = 30\nscheme = " << s.scheme
      << "\n\n[lattice]\ndx = " << num(dx) << "\nnx = " << nx << "\nny = " << ny
      << "\norigin_x = 0\norigin_y = 0\n\n[dem]\n"
      << "thickness = " << num(d) << "\ngravity = " << num(g)
      << "\nliquid_density = " << num(s.rho0)
      << "\n\n[dem:run]\nmode = free_disk\n\n[dem:free_disk]\ndiameter = " << num(d)
      << "\ndensity = " << num(s.density_ratio * s.rho0) << "\nx = " << num(2 * d)
      << "\ny = " << num((s.height_diameters - s.start_diameters) * d)
      << "\n\n[lbm]\nrho0 = " << num(s.rho0) << "\nviscosity = " << num(s.viscosity)
      << "\nthickness = " << num(d)
      << "\ncollision = trt\n\n[lbm:run]\n# fields at the start and the end (96 x 576 nodes each)\n"
      << "output_every = " << steps << "\n";
    write_file_atomic(dir / "settling.ini", o.str());
    const double t0 = wall_seconds();
    run_process(
        {"mush-couple", (dir / "settling.ini").string(), "--out=" + (dir / "settling").string()},
        dir / "settling.console.txt", s.timeout_s);
    const double wall = wall_seconds() - t0;

    // The disk's series: terminal velocity as the mean over the last quarter of the fall.
    std::ifstream in(dir / "settling" / "dem" / "free_disk_series.dat");
    if (!in)
        throw RuntimeFailure("the DEM wrote no free_disk_series.dat in " +
                             (dir / "settling" / "dem").string());
    std::vector<double> t, y, vx, vy, xs;
    std::string line;
    while (std::getline(in, line)) {
        if (line.empty() || line[0] == '#')
            continue;
        std::istringstream f(line);
        double k, tt, x, yy, ux, uy;
        f >> k >> tt >> x >> yy >> ux >> uy;
        t.push_back(tt);
        xs.push_back(x);
        y.push_back(yy);
        vx.push_back(ux);
        vy.push_back(uy);
    }
    if (t.size() < 8)
        throw RuntimeFailure("free_disk_series.dat has too few rows");
    const size_t from = t.size() * 3 / 4;
    double U = 0, umin = 1e300, umax = -1e300, drift = 0;
    for (size_t i = from; i < t.size(); ++i) {
        U += -vy[i];
        umin = std::min(umin, -vy[i]);
        umax = std::max(umax, -vy[i]);
        drift = std::max(drift, std::fabs(xs[i] - 2 * d));
    }
    U /= double(t.size() - from);
    const double Re_t = U * d / nu;
    std::vector<double> Re, T, Y;
    for (size_t i = 0; i < t.size(); ++i) {
        Re.push_back(-vy[i] * d / nu);
        T.push_back(t[i] * u_ref / d);
        Y.push_back(y[i] / d);
    }
    write_table(dir / "settling_velocity.dat", "t_u_ref_over_d y_over_d Re=|v_y| d/nu", {T, Y, Re});
    std::string why;
    draw_plot(dir, "settling_velocity",
              gnuplot_preamble("settling_velocity") +
                  "set xlabel 't u_ref / d'\nset ylabel 'Re = |v_y| d / nu'\nset key bottom "
                  "right\nplot 'settling_velocity.dat' u 1:3 w l t 'coupled LBM-DEM', 259.5 w l "
                  "dt 2 t 'Wachs (2009) 259.5'\n",
              &why);
    {
        char l2[300];
        std::snprintf(l2, sizeof l2,
                      "terminal velocity %.4g m/s (mean over the last quarter, spread %.2g%%), "
                      "lateral drift %.3g d, lattice Mach %.3f; %.1f s wall; runs in %s",
                      U, 100 * (umax - umin) / U, drift / d, U * dt / dx * std::sqrt(3.0), wall,
                      dir.c_str());
        res.notes.push_back(l2);
    }
    res.metrics.push_back(Metric::within("terminal Reynolds number", Re_t, 259.5, 0.05 * 259.5));
    res.metrics.push_back(Metric::at_most("nodes per diameter", double(s.nodes_per_diameter), 32));
    return res;
}

} // namespace mush::coupled

// lbm.cylinder_2d1: Schaefer & Turek (1996) benchmark 2D-1, steady flow past a cylinder at Re 20.
// Channel 2.2 m x 0.41 m, cylinder D = 0.1 m centred at (0.2, 0.2) m, parabolic inflow with
// U_max = 0.3 m/s, nu = 1e-3 m^2/s, rho = 1 kg/m^3. Reference intervals:
//   c_D in [5.57, 5.59], c_L in [0.0104, 0.0110], dp = p(0.15, 0.2) - p(0.25, 0.2) in
//   [0.1172, 0.1176] Pa.
// Run twice: the cylinder as bounce-back nodes with interpolated links (central linear
// interpolation, the exact wall distance per link; MUSH_LBM_CYLINDER_BOUZIDI=1: Bouzidi's rule,
// MUSH_LBM_CYLINDER_STAIRCASE=1: plain half-way staircase), and as a
// partially saturated disk (eps
// from the covered cell area). Inlet: a moving bounce-back column carrying the parabola (velocity
// inlet); He & Luo incompressible equilibrium (see docs/lbm.md); outlet: open edge at rho0
// (non-equilibrium extrapolation); channel walls: bounce-back edges. Forces from the momentum
// exchange (bounce-back) and the PSM solid term.
#include "common/error.hpp"
#include "common/run_directory.hpp"
#include "lbm/geometry/disk.hpp"
#include "validation/cases.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <sstream>

namespace mush::lbm::validation_cases {

namespace {
constexpr double kH = 0.41, kL = 2.2, kD = 0.1, kUmax = 0.3, kNu = 1e-3, kRho = 1.0;

struct Coefficients {
    double cd = 0, cl = 0, dp = 0;
    long steps = 0;
    long period = 0; // steps averaged over (one acoustic period of the channel)
    bool steady = false;
    double wall_s = 0;
};

Coefficients run(size_t nodes_per_diameter, bool psm, double u_max_lattice, bool incompressible,
                 bool interpolated, WallInterpolation scheme, double steady_tolerance) {
    const double dx = kD / nodes_per_diameter;
    SolverParameters p;
    p.ny = static_cast<size_t>(std::lround(kH / dx));
    p.nx = static_cast<size_t>(std::lround(kL / dx)) + 1; // + the inlet column
    p.dx = dx;
    p.dt = u_max_lattice * dx / kUmax;
    p.rho0 = kRho;
    p.viscosity = kNu * kRho;
    p.thickness = 1.0;
    p.collision = CollisionModel::TRT;
    p.edges = {Edge::Wall, Edge::Outflow, Edge::Wall, Edge::Wall}; // outlet at rho0
    p.incompressible = incompressible;
    p.wall_interpolation = scheme;
    p.warn = [](const std::string&) {};
    Solver s(p);
    const size_t nx = p.nx, ny = p.ny, n = nx * ny;
    // Coordinates of add_disk: node (x, y) covers [x dx, (x+1) dx]; the inlet wall (half-way
    // between the inlet column and the first liquid column) is at x = dx, the bottom wall at y = 0.
    const double x0 = dx;
    const Disk cylinder{x0 + 0.2, 0.2, 0.5 * kD, 0, 0, 0};
    std::vector<exchange::NodeKind> kind(n, exchange::NodeKind::Liquid);
    std::vector<double> eps(n, 0.0), us(2 * n, 0.0), rho(n, kRho), vel(2 * n, 0.0);
    auto inflow = [&](size_t y) {
        const double yy = (y + 0.5) * dx;
        return 4.0 * kUmax * yy * (kH - yy) / (kH * kH);
    };
    for (size_t y = 0; y < ny; ++y) {
        kind[y * nx] = exchange::NodeKind::MovingWall;
        us[2 * (y * nx)] = inflow(y);
        for (size_t x = 0; x < nx; ++x)
            vel[2 * (y * nx + x)] = inflow(y);
    }
    std::vector<size_t> body;
    if (psm) {
        add_disk(cylinder, nx, ny, dx, false, false, eps, us);
        for (size_t m = 0; m < n; ++m)
            if (eps[m] > 0)
                body.push_back(m);
    } else {
        body = nodes_inside(cylinder, nx, ny, dx);
        for (size_t m : body)
            kind[m] = exchange::NodeKind::FixedWall;
        if (interpolated) {
            // exact distance along each cut link to the circle (interpolated bounce-back)
            const double cx = cylinder.x / dx - 0.5, cy = cylinder.y / dx - 0.5; // node units
            const double r = cylinder.radius / dx;
            s.set_wall_fraction([=](size_t x, size_t y, int i) {
                const double ex = double(x) - cx, ey = double(y) - cy;
                const double ux = d2q9::cx[i], uy = d2q9::cy[i];
                const double a = ux * ux + uy * uy, b = 2 * (ex * ux + ey * uy);
                const double c = ex * ex + ey * ey - r * r;
                const double disc = b * b - 4 * a * c;
                if (disc < 0)
                    return 0.5;
                const double t = (-b - std::sqrt(disc)) / (2 * a);
                return (t > 0 && t <= 1.0) ? t : 0.5;
            });
        }
    }
    for (size_t m : body) {
        vel[2 * m] = 0;
    }
    s.set_solid(eps, us);
    s.set_node_kind(kind);
    s.initialise(rho, vel);

    const double Umean = 2.0 / 3.0 * kUmax;
    const double scale = 2.0 / (kRho * Umean * Umean * kD); // per unit length (t = 1 m)
    auto body_force = [&] {
        const auto f = s.hydro_force();
        double fx = 0, fy = 0;
        for (size_t m : body) {
            fx += f[2 * m];
            fy += f[2 * m + 1];
        }
        return std::array<double, 2>{fx, fy};
    };
    // Pressure on the axis y = 0.2 at the cylinder's front and back, extrapolated linearly from
    // the two nearest liquid, solid-free nodes of the rows around y = 0.2 (interpolated in y).
    auto surface_pressure = [&](const std::vector<double>& dp, double x_surface, int side) {
        const double yc = 0.2 / dx - 0.5; // node-centre units
        const long y_lo = static_cast<long>(std::floor(yc));
        const double wy = yc - y_lo;
        double value = 0;
        for (int r = 0; r < 2; ++r) {
            const long y = y_lo + r;
            const double xs = x_surface / dx - 0.5;
            long x =
                side < 0 ? static_cast<long>(std::floor(xs)) : static_cast<long>(std::ceil(xs));
            auto ok = [&](long xx) {
                const size_t m = static_cast<size_t>(y) * nx + static_cast<size_t>(xx);
                return s.is_liquid(m) && eps[m] == 0.0;
            };
            while (!ok(x))
                x += side;
            const long x2 = x + side;
            const double p1 = dp[static_cast<size_t>(y) * nx + x];
            const double p2 = dp[static_cast<size_t>(y) * nx + x2];
            // linear through (x, p1), (x2, p2) evaluated at xs
            const double v = p1 + (p2 - p1) * (xs - x) / double(x2 - x);
            value += (r == 0 ? 1.0 - wy : wy) * v;
        }
        return value;
    };

    // The impulsive start leaves the channel ringing as a quarter-wave resonator (velocity inlet
    // closed, pressure outlet open): period 4 L / c_s, 9150 steps at D = 60, and its damping,
    // nu k^2 at k = pi / (2 L), takes ~1e6 steps. Sampled every 500 steps, c_D passed a relative
    // change of 1e-5 at a turning point of that ringing: the c_D, c_L and dp read off there
    // moved by up to 0.8% (c_L) when the stop was tightened. So the coefficients are averaged
    // over whole periods, and steady means two consecutive period means agree.
    const double cs = 1.0 / std::sqrt(3.0);
    const long sample = 100;
    const long period = sample * std::max(1L, std::lround(4.0 * double(nx) / cs / double(sample)));
    const double t0 = mush::wall_seconds();
    Coefficients c, window, previous;
    long in_window = 0;
    int windows = 0;
    const long max_steps = static_cast<long>(
        std::max(1.0, std::pow(2.0, std::log10(1e-5 / steady_tolerance))) * 500.0 * 80 *
        double(nodes_per_diameter) / 20 * 0.1 / u_max_lattice);
    while (c.steps < max_steps) {
        s.run(sample);
        c.steps += sample;
        const auto f = body_force();
        const auto dp = s.pressure_change();
        window.cd += f[0] * scale;
        window.cl += f[1] * scale;
        window.dp += surface_pressure(dp, x0 + 0.15, -1) - surface_pressure(dp, x0 + 0.25, +1);
        if (++in_window * sample < period)
            continue;
        const double k = 1.0 / double(in_window);
        window.cd *= k;
        window.cl *= k;
        window.dp *= k;
        ++windows;
        const bool steady = windows > 2 && std::abs(window.cd - previous.cd) <
                                               steady_tolerance * std::abs(window.cd);
        c.cd = window.cd;
        c.cl = window.cl;
        c.dp = window.dp;
        previous = window;
        window = Coefficients{};
        in_window = 0;
        if (steady) {
            c.steady = true;
            break;
        }
    }
    c.period = period;
    s.check_health();
    c.wall_s = mush::wall_seconds() - t0;
    return c;
}
} // namespace

mush::validation::Case cylinder_2d1() {
    return {"lbm.cylinder_2d1", "Schaefer-Turek 2D-1 (Re 20): drag, lift, pressure difference", [] {
                using mush::validation::Metric;
                // D = 60 nodes at u_max = 0.1 (tau 1.1, 112 s on 2 cores, period-averaged):
                // links c_D and c_L inside their intervals, dp 0.12% low; PSM disk c_L inside,
                // c_D 0.02% and dp 0.25% low (docs/lbm.md); resolution studies:
                // MUSH_LBM_CYLINDER_D=20 MUSH_LBM_CYLINDER_U=0.05 mush validate ...; set
                // MUSH_LBM_CYLINDER_COMPRESSIBLE=1 for the standard (compressible) equilibrium
                const char* env_d = std::getenv("MUSH_LBM_CYLINDER_D");
                const char* env_u = std::getenv("MUSH_LBM_CYLINDER_U");
                const char* env_c = std::getenv("MUSH_LBM_CYLINDER_COMPRESSIBLE");
                const bool incompressible = env_c == nullptr;
                const bool interpolated = std::getenv("MUSH_LBM_CYLINDER_STAIRCASE") == nullptr;
                const WallInterpolation scheme = std::getenv("MUSH_LBM_CYLINDER_BOUZIDI")
                                                     ? WallInterpolation::Bouzidi
                                                     : WallInterpolation::CentralLinear;
                const size_t nd = env_d ? std::strtoul(env_d, nullptr, 10) : 60;
                const double u_lattice = env_u ? std::strtod(env_u, nullptr) : 0.1;
                // Steady when the means of c_D over two consecutive acoustic periods agree to this.
                const char* env_tol = std::getenv("MUSH_LBM_CYLINDER_STEADY");
                const double tol = env_tol ? std::strtod(env_tol, nullptr) : 1e-5;
                if (!(tol > 0 && tol < 1e-2))
                    throw InputError("MUSH_LBM_CYLINDER_STEADY must be in (0, 1e-2)");
                if (nd < 4 || nd % 10 != 0 || !(u_lattice > 0 && u_lattice < 0.3))
                    throw InputError("MUSH_LBM_CYLINDER_D must be a multiple of 10 (>= 10) and "
                                     "MUSH_LBM_CYLINDER_U in (0, 0.3)");
                mush::validation::CaseResult res;
                auto note = [&](bool psm, size_t d, const Coefficients& c) {
                    std::ostringstream os;
                    os << (psm             ? "PSM disk"
                           : !interpolated ? "bounce-back"
                           : scheme == WallInterpolation::Bouzidi
                               ? "Bouzidi interpolated bounce-back"
                               : "central-linear interpolated bounce-back")
                       << ": D = " << d << " nodes, u_max = " << u_lattice
                       << " lattice, TRT Lambda = 3/16, "
                       << (incompressible ? "incompressible" : "compressible")
                       << " equilibrium, tau = "
                       << 3.0 * kNu * (u_lattice * (kD / d) / kUmax) / ((kD / d) * (kD / d)) + 0.5
                       << ", " << c.steps << " steps, means over the last " << c.period
                       << " (the channel's acoustic period), "
                       << (c.steady ? "steady to " : "NOT steady (step budget spent) at ") << tol
                       << " ("
                       << c.wall_s << " s): c_D = " << c.cd << ", c_L = " << c.cl
                       << ", dp = " << c.dp << " Pa";
                    res.notes.push_back(os.str());
                };
                auto metrics = [&](const std::string& tag, const Coefficients& c) {
                    res.metrics.push_back(Metric::within("c_D" + tag, c.cd, 5.58, 0.01));
                    res.metrics.push_back(Metric::within("c_L" + tag, c.cl, 0.0107, 0.0003));
                    res.metrics.push_back(Metric::within("dp" + tag, c.dp, 0.1174, 0.0002, "Pa"));
                };
                // A second run at 2/3 of the resolution gives the grid-converged estimate
                // (Richardson, second order; the benchmark's own reference values are
                // extrapolated too). Measured (session 10) over D 40-60-80 the links' dp
                // converges at order 1.7 and c_L at 1.75, so the estimate is close to the limit.
                const size_t coarse = 10 * static_cast<size_t>(std::lround(double(nd) / 15.0));
                for (bool psm : {false, true}) {
                    const Coefficients c =
                        run(nd, psm, u_lattice, incompressible, interpolated, scheme, tol);
                    const std::string tag = psm             ? " (PSM disk)"
                                            : !interpolated ? " (bounce-back)"
                                            : scheme == WallInterpolation::Bouzidi
                                                ? " (Bouzidi bounce-back)"
                                                : " (interpolated bounce-back)";
                    metrics(tag, c);
                    note(psm, nd, c);
                    if (coarse < 20)
                        continue;
                    const Coefficients k =
                        run(coarse, psm, u_lattice, incompressible, interpolated, scheme, tol);
                    note(psm, coarse, k);
                    const double r = double(nd) / double(coarse), w = 1.0 / (r * r - 1.0);
                    Coefficients e;
                    e.cd = c.cd + w * (c.cd - k.cd);
                    e.cl = c.cl + w * (c.cl - k.cl);
                    e.dp = c.dp + w * (c.dp - k.dp);
                    metrics(tag.substr(0, tag.size() - 1) + ", Richardson D " +
                                std::to_string(coarse) + "-" + std::to_string(nd) + ")",
                            e);
                }
                return res;
            }};
}

} // namespace mush::lbm::validation_cases

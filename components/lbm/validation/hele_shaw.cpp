// lbm.hele_shaw: the through-thickness wall friction -12 mu u / h^2 of a Hele-Shaw cell
// (lbm.hele_shaw_gap = h = 200 um, forcing/hele_shaw.hpp), liquid aluminium (Table 4, C).
//
// 1. Channel: periodic along x, half-way bounce-back walls at y = 0 and W, body force g. With
//    alpha = 12 nu / h^2 and l = sqrt(nu / alpha) = h / sqrt(12) the steady profile solves
//    nu u'' - alpha u = -g:  u(y) = (g / alpha) (1 - cosh((y - W/2) / l) / cosh(W / (2 l))),
//    mean (g / alpha) (1 - (2 l / W) tanh(W / (2 l))). Run at dx = 10 um (W / l = 5.5, the
//    profile resolved) and at the paper's dx = 40 um, dt = 6.66e-4 s (l = 1.4 dx, a = 0.12).
// 2. Uniformly forced periodic box: u = g / alpha exactly.
// 3. Decay of a uniform flow in a periodic box: u(t) = u0 exp(-alpha t), at the paper's step
//    (a = 12 nu dt / h^2 = 0.12) and at a = 5 (h = 31 um: an explicit force would overshoot).
#include "validation/cases.hpp"

#include <sstream>

namespace mush::lbm::validation_cases {

namespace {
constexpr double gap = 200e-6;              // m, the cell's thickness
constexpr double rho0 = 2787, mu = 1.70e-3; // Table 4, simulation C

SolverParameters aluminium(size_t nx, size_t ny, double dx, double dt, double h) {
    SolverParameters p;
    p.nx = nx;
    p.ny = ny;
    p.dx = dx;
    p.dt = dt;
    p.rho0 = rho0;
    p.viscosity = mu;
    p.thickness = 180e-6;
    p.hele_shaw_gap = h;
    p.warn = [](const std::string&) {};
    return p;
}

struct Channel {
    double mean = 0, exact_mean = 0, l2 = 0, a = 0;
    long steps = 0;
};

// Steady channel of n liquid nodes across; g such that the plug speed g / alpha is 0.01 lattice.
Channel channel(size_t n, double dx, double dt) {
    SolverParameters p = aluminium(4, n, dx, dt, gap);
    p.edges = {Edge::Periodic, Edge::Periodic, Edge::Wall, Edge::Wall};
    const Units u = Units::from_physical(p.dx, p.dt, p.rho0, p.viscosity, p.thickness);
    const double nu = u.kinematic_viscosity(), alpha = 12 * nu / (gap * gap);
    const double g = alpha * 0.01 * u.velocity_scale();
    p.body_acceleration = {g, 0};
    Solver s(p);
    const double W = double(n) * dx, l = gap / std::sqrt(12.0);
    Channel c;
    c.a = s.hele_shaw_rate();
    c.exact_mean = g / alpha * (1 - 2 * l / W * std::tanh(W / (2 * l)));
    std::vector<double> prev(n, 0.0);
    for (int chunk = 0; chunk < 400; ++chunk) {
        s.run(200);
        c.steps += 200;
        const auto v = s.velocity();
        double change = 0, sum = 0, num = 0, den = 0;
        for (size_t y = 0; y < n; ++y) {
            const double ux = v[2 * (y * 4 + 1)];
            const double yy = (double(y) + 0.5) * dx - W / 2;
            const double exact = g / alpha * (1 - std::cosh(yy / l) / std::cosh(W / (2 * l)));
            change = std::max(change, std::abs(ux - prev[y]));
            prev[y] = ux;
            sum += ux;
            num += (ux - exact) * (ux - exact);
            den += exact * exact;
        }
        c.mean = sum / double(n);
        c.l2 = std::sqrt(num / den);
        if (change < 1e-12 * g / alpha)
            break;
    }
    return c;
}

// Periodic 8 x 8 box: uniformly forced steady speed over g / alpha.
double forced_box(double dx, double dt) {
    SolverParameters p = aluminium(8, 8, dx, dt, gap);
    p.edges = {Edge::Periodic, Edge::Periodic, Edge::Periodic, Edge::Periodic};
    const Units u = Units::from_physical(p.dx, p.dt, p.rho0, p.viscosity, p.thickness);
    const double alpha = 12 * u.kinematic_viscosity() / (gap * gap);
    const double g = alpha * 0.01 * u.velocity_scale();
    p.body_acceleration = {g, 0};
    Solver s(p);
    s.run(2000);
    return s.velocity()[2 * 9] / (g / alpha);
}

struct Decay {
    double a = 0;
    double ratio_error = 0; // max over steps of |u_n / u_0 / exp(-alpha n dt) - 1|
    double mid_error = 0;   // max |u_n / (u0 exp(-alpha (n + 1/2) dt)) - 1| (Guo's mid-step u)
    long steps = 0;
};

Decay decay(double h) {
    const double dx = 40e-6, dt = 6.66e-4;
    SolverParameters p = aluminium(8, 8, dx, dt, h);
    p.edges = {Edge::Periodic, Edge::Periodic, Edge::Periodic, Edge::Periodic};
    Solver s(p);
    const double u0 = 0.02 * s.units().velocity_scale();
    s.initialise_uniform(rho0, u0, 0.0);
    const double alpha = 12 * s.units().kinematic_viscosity() / (h * h);
    Decay d;
    d.a = s.hele_shaw_rate();
    const double first = s.velocity()[2 * 27];
    // to u / u0 = 1e-6 (the velocity is still far above round-off there)
    d.steps = std::max(1L, static_cast<long>(std::ceil(std::log(1e6) / d.a)));
    for (long k = 0; k <= d.steps; ++k) {
        const double t = double(k) * dt;
        const auto v = s.velocity();
        for (size_t m = 0; m < 64; ++m) {
            d.ratio_error =
                std::max(d.ratio_error, std::abs(v[2 * m] / first / std::exp(-alpha * t) - 1.0));
            d.mid_error = std::max(
                d.mid_error, std::abs(v[2 * m] / (u0 * std::exp(-alpha * (t + 0.5 * dt))) - 1.0));
        }
        s.step();
    }
    return d;
}
} // namespace

mush::validation::Case hele_shaw() {
    return {
        "lbm.hele_shaw",
        "Hele-Shaw wall friction -12 mu u / h^2 (h = 200 um): Brinkman channel, forced box, decay",
        [] {
            using mush::validation::Metric;
            mush::validation::CaseResult res;
            // dx = 10 um at tau = 0.8 (dt from the viscosity)
            const double fine_dx = 10e-6;
            const double fine_dt = Units::dt_for_tau(0.8, fine_dx, rho0, mu);
            const Channel fine = channel(32, fine_dx, fine_dt);
            const Channel paper = channel(32, 40e-6, 6.66e-4);
            res.metrics.push_back(Metric::at_most("channel dx = 10 um: |mean u / exact - 1|",
                                                  std::abs(fine.mean / fine.exact_mean - 1), 0.01));
            res.metrics.push_back(
                Metric::at_most("channel dx = 10 um: L2 rel. profile error", fine.l2, 0.01));
            res.metrics.push_back(
                Metric::at_most("channel dx = 40 um, dt = 6.66e-4 s: |mean u / exact - 1|",
                                std::abs(paper.mean / paper.exact_mean - 1), 0.01));
            res.metrics.push_back(Metric::within("forced box, dx = 40 um: u / (g / alpha)",
                                                 forced_box(40e-6, 6.66e-4), 1.0, 1e-9));
            const Decay d_paper = decay(gap);
            const Decay d_stiff = decay(std::sqrt(12 * mu / rho0 * 6.66e-4 / 5.0)); // a = 5
            res.metrics.push_back(Metric::at_most("decay a = 0.12: max |u/u_0 / exp(-alpha t) - 1|",
                                                  d_paper.ratio_error, 0.01));
            res.metrics.push_back(
                Metric::at_most("decay a = 0.12: max |u / (u0 exp(-alpha (t + dt/2))) - 1|",
                                d_paper.mid_error, 0.01));
            res.metrics.push_back(Metric::at_most("decay a = 5: max |u/u_0 / exp(-alpha t) - 1|",
                                                  d_stiff.ratio_error, 0.01));
            std::ostringstream os;
            os << "channel 32 nodes across, h = 200 um: dx = 10 um, a = 12 nu dt / h^2 = " << fine.a
               << ", mean " << fine.mean << " vs " << fine.exact_mean << " m/s (" << fine.steps
               << " steps); dx = 40 um, a = " << paper.a << ", mean " << paper.mean << " vs "
               << paper.exact_mean << " m/s, L2 " << paper.l2 << " (" << paper.steps
               << " steps). Decay to 1e-6 u0: a = " << d_paper.a << " (" << d_paper.steps
               << " steps), a = " << d_stiff.a << " (" << d_stiff.steps
               << " steps); the read-out velocity is Guo's mid-step value";
            res.notes.push_back(os.str());
            return res;
        }};
}

} // namespace mush::lbm::validation_cases

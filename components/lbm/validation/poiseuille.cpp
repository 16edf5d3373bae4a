// lbm.poiseuille: a channel between two half-way bounce-back walls, periodic along x, driven by a
// body force (Guo). Analytical: u(y) = g / (2 nu) y (H - y) with the walls at y = 0 and H = N dx.
// TRT with Lambda = 3/16 reproduces the parabola to round-off (the wall sits exactly half-way);
// the convergence order is measured with Lambda = 1/4, where the wall slip is O(dx^2).
#include "validation/cases.hpp"

#include <sstream>

namespace mush::lbm::validation_cases {

namespace {
struct Result {
    double l2 = 0;
    long steps = 0;
};

Result run_channel(size_t n, double magic, CollisionModel model, double tau) {
    SolverParameters p = water_lattice(4, n, tau);
    p.collision = model;
    p.trt_magic = magic;
    p.edges = {Edge::Periodic, Edge::Periodic, Edge::Wall, Edge::Wall};
    const double umax_lattice = 0.01;
    const double nu_lattice = (tau - 0.5) / 3.0;
    const double g_lattice = 8.0 * nu_lattice * umax_lattice / (double(n) * double(n));
    Units u = Units::from_physical(p.dx, p.dt, p.rho0, p.viscosity, p.thickness);
    p.body_acceleration = {g_lattice * u.acceleration_scale(), 0.0};
    Solver s(p);
    const double nu = u.kinematic_viscosity(), g = p.body_acceleration[0], H = n * p.dx;
    std::vector<double> exact(n);
    for (size_t y = 0; y < n; ++y) {
        const double yy = (y + 0.5) * p.dx;
        exact[y] = g / (2.0 * nu) * yy * (H - yy);
    }
    std::vector<double> prev(n, 0.0);
    Result r;
    for (int chunk = 0; chunk < 400; ++chunk) {
        s.run(500);
        r.steps += 500;
        const auto v = s.velocity();
        double change = 0, num = 0, den = 0;
        for (size_t y = 0; y < n; ++y) {
            const double ux = v[2 * (y * 4 + 1)];
            change = std::max(change, std::abs(ux - prev[y]));
            prev[y] = ux;
            num += (ux - exact[y]) * (ux - exact[y]);
            den += exact[y] * exact[y];
        }
        r.l2 = std::sqrt(num / den);
        if (change < 1e-13 * umax_lattice * u.velocity_scale())
            break;
    }
    return r;
}
} // namespace

double poiseuille_l2_error(size_t n, double magic, CollisionModel model, double tau) {
    return run_channel(n, magic, model, tau).l2;
}

mush::validation::Case poiseuille() {
    return {"lbm.poiseuille",
            "body-force channel flow between bounce-back walls (TRT): L2 error and order",
            [] {
                using mush::validation::Metric;
                mush::validation::CaseResult res;
                const double tau = 0.8;
                const Result magic32 = run_channel(32, 3.0 / 16.0, CollisionModel::TRT, tau);
                const Result e16 = run_channel(16, 0.25, CollisionModel::TRT, tau);
                const Result e32 = run_channel(32, 0.25, CollisionModel::TRT, tau);
                const Result e64 = run_channel(64, 0.25, CollisionModel::TRT, tau);
                const Result b32 = run_channel(32, 0.0, CollisionModel::BGK, tau);
                res.metrics.push_back(
                    Metric::at_most("L2 rel. error, 32 across, TRT Lambda=3/16", magic32.l2, 1e-3));
                res.metrics.push_back(
                    Metric::at_most("L2 rel. error, 32 across, TRT Lambda=1/4", e32.l2, 1e-3));
                res.metrics.push_back(
                    Metric::at_most("L2 rel. error, 32 across, BGK", b32.l2, 1e-3));
                res.metrics.push_back(Metric::at_least("order 16-32 (TRT Lambda=1/4)",
                                                       observed_order(e16.l2, e32.l2), 1.9));
                res.metrics.push_back(Metric::at_least("order 32-64 (TRT Lambda=1/4)",
                                                       observed_order(e32.l2, e64.l2), 1.9));
                std::ostringstream os;
                os << "tau = " << tau << ", u_max = 0.01 lattice, channel 4 x N, steady state to "
                   << "1e-13 relative change; L2 errors 16/32/64 (Lambda=1/4): " << e16.l2 << " / "
                   << e32.l2 << " / " << e64.l2;
                res.notes.push_back(os.str());
                return res;
            }};
}

} // namespace mush::lbm::validation_cases

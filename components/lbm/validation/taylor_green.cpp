// lbm.taylor_green: the decaying Taylor-Green vortex on a periodic N x N lattice,
//   u = -U cos(kx) sin(ky), v = U sin(kx) cos(ky),  amplitude ~ exp(-nu (kx^2 + ky^2) t).
// The decay rate is fitted from the mode amplitude between 0.1 and 1 decay time and compared
// with nu (kx^2 + ky^2); resolutions 16, 32, 64 in diffusive scaling (tau fixed, U ~ 1/N).
#include "validation/cases.hpp"

#include <numbers>
#include <sstream>

namespace mush::lbm::validation_cases {

namespace {
double decay_rate_error(size_t n, double tau, CollisionModel model = CollisionModel::TRT) {
    SolverParameters p = water_lattice(n, n, tau);
    p.collision = model;
    p.edges = {Edge::Periodic, Edge::Periodic, Edge::Periodic, Edge::Periodic};
    Solver s(p);
    const Units& u = s.units();
    const double k = 2.0 * std::numbers::pi / (n * p.dx);
    const double U = 0.04 * 16.0 / n * u.velocity_scale();
    std::vector<double> rho(n * n), vel(2 * n * n), mode(n * n);
    double mode_norm = 0;
    for (size_t y = 0; y < n; ++y)
        for (size_t x = 0; x < n; ++x) {
            const double X = (x + 0.5) * p.dx, Y = (y + 0.5) * p.dx;
            const size_t m = y * n + x;
            vel[2 * m] = -U * std::cos(k * X) * std::sin(k * Y);
            vel[2 * m + 1] = U * std::sin(k * X) * std::cos(k * Y);
            const double pr = -p.rho0 * U * U / 4.0 * (std::cos(2 * k * X) + std::cos(2 * k * Y));
            rho[m] = p.rho0 + pr / u.sound_speed_squared();
            mode[m] = -std::cos(k * X) * std::sin(k * Y);
            mode_norm += mode[m] * mode[m];
        }
    s.initialise(rho, vel);
    const double rate = u.kinematic_viscosity() * 2.0 * k * k; // 1/s
    const long decay_steps = static_cast<long>(std::round(1.0 / rate / p.dt));
    auto amplitude = [&] {
        const auto v = s.velocity();
        double a = 0;
        for (size_t m = 0; m < n * n; ++m)
            a += v[2 * m] * mode[m];
        return a / mode_norm;
    };
    const long t1 = decay_steps / 10;
    s.run(t1);
    const double a1 = amplitude();
    s.run(decay_steps - t1);
    const double a2 = amplitude();
    const double measured = std::log(a1 / a2) / ((decay_steps - t1) * p.dt);
    return (measured - rate) / rate;
}
} // namespace

double taylor_green_decay_error(size_t n, double tau, CollisionModel model) {
    return decay_rate_error(n, tau, model);
}

mush::validation::Case taylor_green() {
    return {"lbm.taylor_green", "decaying Taylor-Green vortex: decay rate and its convergence", [] {
                using mush::validation::Metric;
                const double tau = 0.8;
                const double e16 = decay_rate_error(16, tau), e32 = decay_rate_error(32, tau),
                             e64 = decay_rate_error(64, tau);
                mush::validation::CaseResult res;
                res.metrics.push_back(
                    Metric::at_most("|decay rate error|, N=32", std::abs(e32), 0.005));
                res.metrics.push_back(
                    Metric::at_most("|decay rate error|, N=64", std::abs(e64), 0.005));
                res.metrics.push_back(Metric::at_least(
                    "order 16-32", observed_order(std::abs(e16), std::abs(e32)), 1.9));
                res.metrics.push_back(Metric::at_least(
                    "order 32-64", observed_order(std::abs(e32), std::abs(e64)), 1.9));
                std::ostringstream os;
                os << "TRT Lambda = 3/16, tau = " << tau
                   << ", U = 0.64/N lattice; relative decay-rate errors 16/32/64: " << e16 << " / "
                   << e32 << " / " << e64;
                res.notes.push_back(os.str());
                return res;
            }};
}

} // namespace mush::lbm::validation_cases

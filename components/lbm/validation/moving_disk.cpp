// lbm.moving_disk: a partially saturated disk translating through a periodic lattice (its solid
// fraction re-projected every step) against the same disk held still. Galilean invariance:
//   still:  disk at rest, body force g on the liquid -> mean liquid velocity U_s, drag F_s;
//   moving: disk at -U_s, the same g -> the liquid stays (on average) at rest, drag F_m.
// The drag per relative speed F / (mu (U - V)) must agree within 3% (time-averaged over whole
// node passages). And a disk carried by a uniform flow at its own speed must feel no force.
#include "lbm/geometry/disk.hpp"
#include "validation/cases.hpp"

#include <sstream>

namespace mush::lbm::validation_cases {

namespace {
constexpr size_t kCell = 64;
constexpr double kRadiusNodes = 12.3;

struct Drag {
    double force = 0;        // N per m, x
    double relative_u = 0;   // m/s, mean liquid velocity minus disk velocity
};

void place(Solver& s, double x_nodes, double vx) {
    const double dx = s.parameters().dx;
    std::vector<double> eps(kCell * kCell, 0.0), us(2 * kCell * kCell, 0.0);
    add_disk({x_nodes * dx, 32.0 * dx, kRadiusNodes * dx, vx, 0, 0}, kCell, kCell, dx, true, true,
             eps, us);
    s.set_solid(eps, us);
}

double mean_ux(const Solver& s) {
    const auto v = s.velocity();
    double U = 0;
    for (size_t m = 0; m < kCell * kCell; ++m)
        U += v[2 * m];
    return U / double(kCell * kCell);
}

// Runs with the disk at velocity vx (m/s), averaging over `average_steps` after `settle_steps`.
Drag run(double g, double vx, long settle_steps, long average_steps) {
    SolverParameters p = water_lattice(kCell, kCell, 0.9);
    p.edges = {Edge::Periodic, Edge::Periodic, Edge::Periodic, Edge::Periodic};
    Solver s(p);
    s.set_body_acceleration(g, 0.0);
    const double v_nodes = vx * p.dt / p.dx; // nodes per step
    double x = 32.0;
    Drag d;
    for (long k = 0; k < settle_steps + average_steps; ++k) {
        place(s, x, vx);
        s.step();
        x += v_nodes;
        if (k >= settle_steps) {
            d.force += s.total_hydro_force()[0];
            d.relative_u += mean_ux(s) - vx;
        }
    }
    s.check_health();
    d.force /= double(average_steps) * p.thickness;
    d.relative_u /= double(average_steps);
    return d;
}
} // namespace

mush::validation::Case moving_disk() {
    return {"lbm.moving_disk", "PSM disk translating vs held still; no force when co-moving", [] {
                using mush::validation::Metric;
                SolverParameters p = water_lattice(kCell, kCell, 0.9);
                const Units u = Units::from_physical(p.dx, p.dt, p.rho0, p.viscosity, p.thickness);
                // body force giving a mean liquid speed of ~0.01 lattice past the still disk (Re ~ 1)
                const double g = 9.0e-6 * u.acceleration_scale();
                const Drag still = run(g, 0.0, 8000, 2000);
                const double V = -still.relative_u; // the moving disk goes against that flow
                const long passage = static_cast<long>(std::round(1.0 / (std::abs(V) / u.velocity_scale())));
                const Drag moving = run(g, V, 8000, 20 * passage);
                const double k_still = still.force / (p.viscosity * still.relative_u);
                const double k_moving = moving.force / (p.viscosity * moving.relative_u);

                // Co-moving: uniform liquid at the disk's speed, no body force.
                Solver s([&] {
                    SolverParameters q = p;
                    q.edges = {Edge::Periodic, Edge::Periodic, Edge::Periodic, Edge::Periodic};
                    return q;
                }());
                s.initialise_uniform(p.rho0, V, 0.0);
                double x = 32.0, fmax = 0;
                for (long k = 0; k < 10 * passage; ++k) {
                    place(s, x, V);
                    s.step();
                    x += V * p.dt / p.dx;
                    fmax = std::max(fmax, std::abs(s.total_hydro_force()[0]) / p.thickness);
                }
                const double drag_at_v = k_still * p.viscosity * std::abs(V);

                mush::validation::CaseResult res;
                res.metrics.push_back(Metric::within("F/(mu U_rel) moving / still", k_moving / k_still,
                                                     1.0, 0.03));
                res.metrics.push_back(Metric::at_most("co-moving |F| / drag at that speed",
                                                      fmax / drag_at_v, 1e-6));
                std::ostringstream os;
                os << kCell << "^2 periodic cell, disk radius " << kRadiusNodes
                   << " nodes, TRT tau = 0.9; still: U_rel = " << still.relative_u / u.velocity_scale()
                   << " lattice, K = " << k_still << "; moving at " << V / u.velocity_scale()
                   << " lattice (" << passage << " steps per node), averaged over 20 node passages: "
                   << "K = " << k_moving;
                res.notes.push_back(os.str());
                return res;
            }};
}

} // namespace mush::lbm::validation_cases

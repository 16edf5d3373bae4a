// lbm.couette: liquid between a fixed bottom wall and a top wall sliding at u_w (moving
// bounce-back), periodic along x. Analytical: the linear profile u = u_w y / H, which the LBM
// reproduces exactly once steady; also checks that the sliding wall conserves mass.
#include "validation/cases.hpp"

#include <sstream>

namespace mush::lbm::validation_cases {

mush::validation::Case couette() {
    return {"lbm.couette", "sliding-wall channel (moving bounce-back): linear profile, mass", [] {
                using mush::validation::Metric;
                using exchange::NodeKind;
                const size_t n = 16, nx = 4, ny = n + 2;
                SolverParameters p = water_lattice(nx, ny, 1.0);
                p.edges = {Edge::Periodic, Edge::Periodic, Edge::Wall, Edge::Wall};
                Solver s(p);
                const double uw = 0.02 * s.units().velocity_scale();
                std::vector<NodeKind> kind(nx * ny, NodeKind::Liquid);
                std::vector<double> eps(nx * ny, 0.0), us(2 * nx * ny, 0.0);
                for (size_t x = 0; x < nx; ++x) {
                    kind[x] = NodeKind::FixedWall;
                    kind[(ny - 1) * nx + x] = NodeKind::MovingWall;
                    us[2 * ((ny - 1) * nx + x)] = uw;
                }
                s.set_solid(eps, us);
                s.set_node_kind(kind);
                const double mass0 = s.total_mass();
                double err = 0;
                long steps = 0;
                for (int chunk = 0; chunk < 100; ++chunk) {
                    s.run(1000);
                    steps += 1000;
                    const auto v = s.velocity();
                    err = 0;
                    for (size_t y = 1; y + 1 < ny; ++y) {
                        const double exact = uw * (y - 0.5) / double(n);
                        for (size_t x = 0; x < nx; ++x)
                            err = std::max(err, std::abs(v[2 * (y * nx + x)] - exact) / uw);
                    }
                    if (err < 1e-12)
                        break;
                }
                const double mass_drift = std::abs(s.total_mass() - mass0) / mass0;
                mush::validation::CaseResult res;
                res.metrics.push_back(Metric::at_most("max |u - u_exact| / u_w", err, 1e-10));
                res.metrics.push_back(Metric::at_most("relative mass change", mass_drift, 1e-12));
                std::ostringstream os;
                os << n << " liquid nodes across, TRT tau = 1, u_w = 0.02 lattice, " << steps
                   << " steps";
                res.notes.push_back(os.str());
                return res;
            }};
}

} // namespace mush::lbm::validation_cases

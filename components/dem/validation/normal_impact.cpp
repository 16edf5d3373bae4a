// dem.normal_impact: two linear-elastic disks meet head-on, no damping, no friction. References:
// restitution 1, contact duration pi sqrt(m_eff / k_n) (half a period of the contact spring).
#include "simulation.hpp"
#include "validation/cases.hpp"

#include <cmath>
#include <numbers>

namespace mush::dem::cases {

using mush::validation::CaseResult;
using mush::validation::Metric;

mush::validation::Case normal_impact() {
    return {"dem.normal_impact",
            "two linear-elastic disks, head-on: restitution and contact time",
            [] {
                Parameters p;
                p.contact.plastic = false;
                p.contact.kn_elastic = 4e-3; // N/m, Table 3 k_n,e
                p.contact.friction = 0;
                p.contact.rolling = 0;
                const double r = 60e-6, rho = 2620;
                const double m = rho * std::numbers::pi * r * r * p.thickness;
                const double m_eff = 0.5 * m;
                const double t_contact = std::numbers::pi * std::sqrt(m_eff / p.contact.kn_elastic);
                p.dt = t_contact / 4000;
                Simulation sim(p);
                const double gap = 0.1 * r, v0 = 1e-4;
                sim.add_body({{{-r - gap, 0}, r}}, rho);
                sim.add_body({{{r + gap, 0}, r}}, rho);
                sim.mutable_bodies().velocity[0] = {v0, 0};
                sim.mutable_bodies().velocity[1] = {-v0, 0};
                // Contact start and end times from the overlap, interpolated within a step.
                double t_start = -1, t_end = -1, prev_overlap = -2 * gap, prev_t = 0;
                const double t_max = 2 * gap / v0 + 3 * t_contact;
                while (sim.time() < t_max && t_end < 0) {
                    sim.step();
                    const auto& x = sim.bodies().position;
                    const double overlap = 2 * r - (x[1] - x[0]).norm();
                    if (prev_overlap <= 0 && overlap > 0)
                        t_start = prev_t + (sim.time() - prev_t) * (-prev_overlap) /
                                               (overlap - prev_overlap);
                    if (t_start >= 0 && prev_overlap > 0 && overlap <= 0)
                        t_end = prev_t + (sim.time() - prev_t) * prev_overlap /
                                             (prev_overlap - overlap);
                    prev_overlap = overlap;
                    prev_t = sim.time();
                }
                sim.advance(10);
                const double v_after =
                    (sim.bodies().velocity[0] - sim.bodies().velocity[1]).norm() / 2;
                // Positions live at whole steps, velocities at half steps: the overlap that
                // decides the force is the one at whole steps, so interpolated times are exact
                // to O(dt^2).
                CaseResult res;
                res.metrics.push_back(
                    Metric::within("restitution", v_after / v0, 1.0, 1e-6));
                res.metrics.push_back(Metric::within("contact_time / reference",
                                                     (t_end - t_start) / t_contact, 1.0, 0.005));
                res.notes.push_back("r = 60 um, rho = 2620 kg/m^3, t = 1 m, k_n = 4e-3 N/m, "
                                    "dt = t_c / 4000; t_c = " + std::to_string(t_contact) + " s");
                return res;
            }};
}

} // namespace mush::dem::cases

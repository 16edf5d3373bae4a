// dem.oblique_impact: a disk (no spin) hits a fixed wall at incidence theta from the normal,
// mu = 0.092, elastic normal law (e = 1). In the sliding regime, tan(theta) > 3 mu (1 + e) for a
// disk (I = m R^2 / 2), the rigid-body impulse solution gives the rebound tangential velocity
//   v_t' = v_t - mu (1 + e) v_n   and spin   omega' = 2 mu (1 + e) v_n / R.
#include "simulation.hpp"
#include "validation/cases.hpp"

#include <cmath>
#include <numbers>
#include <string>

namespace mush::dem::cases {

using mush::validation::CaseResult;
using mush::validation::Metric;

mush::validation::Case oblique_impact() {
    return {"dem.oblique_impact",
            "disk on a wall at 5-85 degrees, mu = 0.092: rebound vs rigid-body sliding solution",
            [] {
                // Impact speed small enough that the peak overlap (v sqrt(m / k)) stays near
                // 0.2% of R: the lever arm to the contact point is then R within 0.1%.
                const double mu = 0.092, e = 1.0, r = 60e-6, rho = 2620, v = 2e-6;
                CaseResult res;
                double worst_vt = 0, worst_spin = 0;
                int compared = 0;
                std::string skipped;
                for (int deg = 5; deg <= 85; deg += 5) {
                    const double th = deg * std::numbers::pi / 180;
                    const double vn = v * std::cos(th), vt = v * std::sin(th);
                    Parameters p;
                    p.contact.kn_wall = 6e-3;
                    p.contact.wall_friction = mu;
                    p.contact.wall_rolling = 0;
                    p.contact.kappa = 2;
                    const double m = rho * std::numbers::pi * r * r * p.thickness;
                    p.dt = std::numbers::pi * std::sqrt(m / p.contact.kn_wall) / 4000;
                    Simulation sim(p);
                    Wall w;
                    w.a = {-1, 0};
                    w.b = {1, 0};
                    w.inward_normal = {0, 1};
                    sim.add_wall(w);
                    sim.add_body({{{0, r * 1.01}, r}}, rho);
                    sim.mutable_bodies().velocity[0] = {vt, -vn};
                    const double t_end = 0.01 * r / vn + 2 * std::numbers::pi *
                                                             std::sqrt(m / p.contact.kn_wall);
                    while (sim.time() < t_end)
                        sim.step();
                    const double vt_ref = vt - mu * (1 + e) * vn;
                    const double w_ref = -2 * mu * (1 + e) * vn / r; // clockwise for +x motion
                    const double vt_sim = sim.bodies().velocity[0].x();
                    const double w_sim = sim.bodies().angular_velocity[0];
                    if (std::tan(th) <= 3 * mu * (1 + e)) {
                        skipped += std::to_string(deg) + " ";
                        continue;
                    }
                    worst_vt = std::max(worst_vt, std::fabs(vt_sim - vt_ref) / std::fabs(vt_ref));
                    worst_spin = std::max(worst_spin, std::fabs(w_sim - w_ref) / std::fabs(w_ref));
                    ++compared;
                    res.notes.push_back(std::to_string(deg) + " deg: v_t'/ref = " +
                                        std::to_string(vt_sim / vt_ref) + ", omega'/ref = " +
                                        std::to_string(w_sim / w_ref));
                }
                res.metrics.push_back(
                    Metric::at_most("max rel. error tangential velocity", worst_vt, 0.02));
                res.metrics.push_back(Metric::at_most("max rel. error spin", worst_spin, 0.02));
                res.metrics.push_back(Metric::at_least("sliding angles compared", compared, 10));
                res.notes.push_back("not in the sliding regime (rigid solution not applicable): " +
                                    skipped + "deg");
                return res;
            }};
}

} // namespace mush::dem::cases

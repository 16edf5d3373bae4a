// dem.plastic_cycle: two grains driven kinematically through load past yield, unload, reload past
// the previous maximum and full unload. Every step's contact force is compared with the law of
// Fig. 2a written independently from the largest overlap reached so far.
#include "simulation.hpp"
#include "validation/cases.hpp"

#include <algorithm>
#include <cmath>

namespace mush::dem::cases {

using mush::validation::CaseResult;
using mush::validation::Metric;

namespace {
// Fig. 2a from the history's largest overlap U_max: elastic to (U_y, F_y), plastic slope after;
// unloading line of slope k_e from (U_max, F(U_max)), zero below U_res.
double fig2a(double U, double U_max, double ke, double kp, double Uy) {
    const double Fy = ke * Uy;
    double U_res = 0;
    if (U_max > Uy)
        U_res = U_max - (Fy + kp * (U_max - Uy)) / ke;
    const double elastic = ke * (U - U_res);
    const double plastic = Fy + kp * (U - Uy);
    return std::max(0.0, std::min(elastic, plastic));
}
} // namespace

mush::validation::Case plastic_cycle() {
    return {"dem.plastic_cycle",
            "elastic-plastic normal law (Fig. 2a): load, unload, reload, unload",
            [] {
                Parameters p;
                p.contact.plastic = true;
                p.contact.kn_elastic = 4e-3;
                // A plastic slope 1/40 of the elastic one (Table 3's 1e-7 N/m is tested too,
                // below): large enough that the plastic branch is visible in the plot.
                const double kps[2] = {1e-4, 1e-7};
                const double Uy = 4e-7 + 4e-6; // U_0 + dU_y with F_0 = 1.6e-8 N (sample C)
                p.contact.yield_overlap = Uy;
                p.contact.friction = 0;
                p.contact.rolling = 0;
                p.dt = 1e-3;
                const double r = 60e-6;
                double worst = 0;
                long steps = 0;
                double final_residual = 0, expected_residual = 0;
                for (double kp : kps) {
                    p.contact.kn_plastic = kp;
                    Simulation sim(p);
                    // Heavy bodies: the contact force cannot bend the driven path within a step.
                    sim.add_body({{{-r, 0}, r}}, 1e15);
                    sim.add_body({{{r, 0}, r}}, 1e15);
                    // Overlap path (piecewise linear in time): 0 -> 3 Uy -> 1.5 Uy -> 5 Uy -> 0.
                    const double path[] = {0, 3 * Uy, 1.5 * Uy, 5 * Uy, 0};
                    const int steps_per_leg = 2000;
                    double U_max = 0;
                    for (int leg = 0; leg < 4; ++leg)
                        for (int s = 0; s < steps_per_leg; ++s) {
                            const double dU = (path[leg + 1] - path[leg]) / steps_per_leg;
                            // Each body moves half of dU toward the other in one step.
                            auto& b = sim.mutable_bodies();
                            b.velocity[0] = {0.5 * dU / p.dt, 0};
                            b.velocity[1] = {-0.5 * dU / p.dt, 0};
                            b.angular_velocity[0] = b.angular_velocity[1] = 0;
                            sim.step();
                            for (const auto& c : sim.contacts()) {
                                if (c.circle_i < 0)
                                    continue;
                                U_max = std::max(U_max, c.overlap);
                                const double ref = fig2a(c.overlap, U_max, p.contact.kn_elastic,
                                                         kp, Uy);
                                const double fn = c.force_on_j.dot(c.normal);
                                worst = std::max(worst, std::fabs(fn - ref) /
                                                            (p.contact.kn_elastic * Uy));
                                final_residual = c.residual_overlap;
                                ++steps;
                            }
                        }
                    expected_residual =
                        U_max - (p.contact.kn_elastic * Uy + kp * (U_max - Uy)) /
                                    p.contact.kn_elastic;
                }
                CaseResult res;
                res.metrics.push_back(
                    Metric::at_most("max |F - F_fig2a| / F_y", worst, 1e-9));
                res.metrics.push_back(Metric::within("residual overlap U_res / expected",
                                                     final_residual / expected_residual, 1.0,
                                                     1e-9));
                res.metrics.push_back(Metric::at_least("contact steps compared", double(steps),
                                                       7000));
                res.notes.push_back("k_n,e = 4e-3 N/m, U_y = 4.4 um; k_n,p = 1e-4 and 1e-7 N/m; "
                                    "path 0 -> 3U_y -> 1.5U_y -> 5U_y -> 0");
                return res;
            }};
}

} // namespace mush::dem::cases

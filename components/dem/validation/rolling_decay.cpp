// dem.rolling_decay: a disk rolling on a horizontal wall under gravity with PFC rolling
// resistance (mu_r = 0.5). With the full rolling moment mu_r R m g about the contact point and
// I_contact = 3/2 m R^2, the disk decelerates at (2/3) mu_r g. (Taking the effective radius of a
// wall contact as R/2 would give half of that.)
#include "simulation.hpp"
#include "validation/cases.hpp"

#include <cmath>
#include <numbers>
#include <vector>

namespace mush::dem::cases {

using mush::validation::CaseResult;
using mush::validation::Metric;

mush::validation::Case rolling_decay() {
    return {"dem.rolling_decay",
            "spinning disk on a plane under gravity decelerates at (2/3) mu_r g",
            [] {
                const double r = 60e-6, rho = 2620, g = 9.81, mu_r = 0.5;
                Parameters p;
                p.gravity = {0, -g};
                p.contact.kn_wall = 1e3; // stiff plane: static overlap 0.5% of R
                p.contact.wall_friction = 1.0;
                p.contact.wall_rolling = mu_r;
                const double m = rho * std::numbers::pi * r * r * p.thickness;
                p.dt = 0.02 * std::sqrt(m / p.contact.kn_wall);
                Simulation sim(p);
                Wall w;
                w.a = {-1, 0};
                w.b = {1, 0};
                sim.add_wall(w);
                const double overlap0 = m * g / p.contact.kn_wall;
                sim.add_body({{{0, r - overlap0}, r}}, rho);
                const double v0 = 0.02;
                sim.mutable_bodies().velocity[0] = {v0, 0};
                sim.mutable_bodies().angular_velocity[0] = -v0 / r;
                const double a_ref = 2.0 / 3.0 * mu_r * g;
                const double t_stop = v0 / a_ref;
                // Least-squares slope of v(t) over the middle 80% of the roll.
                std::vector<double> ts, vs;
                while (sim.time() < 0.9 * t_stop) {
                    sim.step();
                    if (sim.time() > 0.1 * t_stop) {
                        ts.push_back(sim.time() - 0.5 * sim.dt()); // velocities at half steps
                        vs.push_back(sim.bodies().velocity[0].x());
                    }
                }
                double st = 0, sv = 0, stt = 0, stv = 0;
                const double n = double(ts.size());
                for (size_t k = 0; k < ts.size(); ++k) {
                    st += ts[k];
                    sv += vs[k];
                    stt += ts[k] * ts[k];
                    stv += ts[k] * vs[k];
                }
                const double slope = (n * stv - st * sv) / (n * stt - st * st);
                CaseResult res;
                res.metrics.push_back(Metric::within("deceleration / ((2/3) mu_r g)",
                                                     -slope / a_ref, 1.0, 0.01));
                res.notes.push_back("R = 60 um, mu_r = 0.5, mu = 1, k_n,wall = 1e3 N/m, v0 = 2 cm/s; "
                                    "fit over " + std::to_string(ts.size()) + " steps");
                return res;
            }};
}

} // namespace mush::dem::cases

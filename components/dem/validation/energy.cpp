// dem.energy: 2000 frictionless linear-elastic disks in a fixed box, no damping, 1e5 steps. The
// total energy (kinetic + contact springs, both at whole steps) must drift less than 0.1%.
#include "simulation.hpp"
#include "validation/cases.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>

namespace mush::dem::cases {

using mush::validation::CaseResult;
using mush::validation::Metric;

mush::validation::Case energy() {
    return {"dem.energy", "2000 frictionless elastic disks in a box: energy drift over 1e5 steps",
            [] {
                const int n = 2000;
                const long steps = 100000;
                const double rho = 2620, r_mean = 50e-6;
                Parameters p;
                p.contact.plastic = false;
                p.contact.kn_elastic = 4e-3;
                p.contact.kn_wall = 4e-3;
                p.contact.friction = p.contact.wall_friction = 0;
                p.contact.rolling = p.contact.wall_rolling = 0;
                Simulation sim(p);
                // Disks on a jittered square lattice (area fraction ~0.55), random velocities.
                const int side = int(std::ceil(std::sqrt(double(n))));
                const double spacing = 2.4 * r_mean, L = side * spacing;
                std::mt19937_64 rng(42);
                std::uniform_real_distribution<double> U(-1, 1);
                for (int k = 0; k < n; ++k) {
                    const double r = r_mean * (1 + 0.15 * U(rng));
                    const Vec2 c{(k % side + 0.5) * spacing + 0.1 * r * U(rng),
                                 (k / side + 0.5) * spacing + 0.1 * r * U(rng)};
                    sim.add_body({{c, r}}, rho);
                }
                const double m_mean = rho * std::numbers::pi * r_mean * r_mean * p.thickness;
                const double v_rms = 0.05 * r_mean / std::sqrt(m_mean / p.contact.kn_elastic);
                for (int k = 0; k < n; ++k)
                    sim.mutable_bodies().velocity[size_t(k)] = {v_rms * U(rng), v_rms * U(rng)};
                const Vec2 corners[4] = {{0, 0}, {L, 0}, {L, L}, {0, L}};
                for (int k = 0; k < 4; ++k) {
                    Wall w;
                    w.a = corners[k];
                    w.b = corners[(k + 1) % 4];
                    sim.add_wall(w);
                }
                const double t_c = std::sqrt(0.5 * m_mean * 0.7 / p.contact.kn_elastic);
                Parameters q = sim.parameters();
                q.dt = 0.02 * t_c; // ~1/150 of the shortest contact duration
                sim.set_parameters(q);
                sim.step();
                const double e0 = sim.energy().kinetic + sim.energy().elastic;
                double worst = 0;
                for (long s = 1; s < steps; ++s) {
                    sim.step();
                    const double e = sim.energy().kinetic + sim.energy().elastic;
                    worst = std::max(worst, std::fabs(e / e0 - 1));
                }
                const double e1 = sim.energy().kinetic + sim.energy().elastic;
                CaseResult res;
                res.metrics.push_back(Metric::at_most("|E_end / E_0 - 1|", std::fabs(e1 / e0 - 1),
                                                      1e-3));
                res.metrics.push_back(Metric::at_most("max |E / E_0 - 1|", worst, 1e-3));
                res.notes.push_back("2000 disks r = 50 um +-15%, k_n = 4e-3 N/m, dt = " +
                                    std::to_string(q.dt) + " s, " + std::to_string(steps) +
                                    " steps, " + std::to_string(sim.contacts().size()) +
                                    " contacts at the end");
                return res;
            }};
}

} // namespace mush::dem::cases

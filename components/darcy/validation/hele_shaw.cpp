// darcy.hele_shaw: the cell walls' friction -12 mu u_f / h^2 on the liquid (lbm.hele_shaw_gap =
// h = 200 um) in Darcy form, 1/k_eff = 1/k + 12 / (phi h^2).
// 1. Uniform flux through an empty lattice (pressure drop dp over L, walls on the sides), in the
//    Stokes-free liquid (k infinite): k_measured = mu q L / dp = h^2 / 12, the Hele-Shaw
//    permeability; with the pore liquid (k = dx^2/12): 1 / (12/dx^2 + 12/h^2).
// 2. The same liquid driven by a body force in a periodic box: q = k_eff rho0 g / mu.
// 3. A uniform pack (eps = 0.4) moving at V in a periodic box, no pressure gradient: the walls
//    hold the liquid back, mu q / k + 12 mu (q / phi + V) / h^2 = 0, and the force on the
//    solid is the drag phi mu q / k per volume (what the walls take is not on the solid).
#include "validation/cases.hpp"

#include <cmath>
#include <sstream>

namespace mush::darcy::validation_cases {

namespace {
constexpr double gap = 200e-6;

double mean_flux_x(const Solver& s) {
    const auto q = s.darcy_flux();
    double sum = 0;
    for (size_t m = 0; m < s.nodes(); ++m)
        sum += q[2 * m];
    return sum / double(s.nodes());
}

// k measured from a pressure drop across nx nodes (pressure at the edge faces: L = nx dx)
double measured_permeability(double liquid_permeability) {
    Parameters p = sample_c_liquid(40, 10);
    p.edges = {Edge::Pressure, Edge::Outflow, Edge::Wall, Edge::Wall};
    const double dp = 1.0;
    p.edge_value = {dp, 0, 0, 0};
    p.liquid_permeability = liquid_permeability;
    p.hele_shaw_gap = gap;
    Solver s(p);
    s.step();
    return p.viscosity * mean_flux_x(s) * (double(p.nx) * p.dx) / dp;
}
} // namespace

mush::validation::Case hele_shaw() {
    return {"darcy.hele_shaw",
            "Hele-Shaw wall friction (h = 200 um): empty-cell permeability h^2/12, forced box, "
            "moving pack",
            [] {
                using mush::validation::Metric;
                mush::validation::CaseResult res;
                const double k_hs = gap * gap / 12, dx = 40e-6;
                const double k_free = measured_permeability(0.0);
                const double k_pore_exact = 1.0 / (12 / (dx * dx) + 12 / (gap * gap));
                const double k_pore = measured_permeability(dx * dx / 12);
                res.metrics.push_back(Metric::within("empty cell, Stokes-free liquid: k / (h^2/12)",
                                                     k_free / k_hs, 1.0, 0.01));
                res.metrics.push_back(
                    Metric::within("empty cell, pore liquid: k / (1/(12/dx^2 + 12/h^2))",
                                   k_pore / k_pore_exact, 1.0, 0.01));

                // body force, periodic, pore liquid
                Parameters p = sample_c_liquid(8, 8);
                p.edges = {Edge::Periodic, Edge::Periodic, Edge::Periodic, Edge::Periodic};
                p.liquid_permeability = dx * dx / 12;
                p.hele_shaw_gap = gap;
                p.body_acceleration = {9.81, 0};
                double forced = 0;
                {
                    Solver s(p);
                    s.step();
                    forced = mean_flux_x(s) / (k_pore_exact * p.rho0 * 9.81 / p.viscosity);
                }
                res.metrics.push_back(Metric::within("forced periodic box: q / (k_eff rho0 g / mu)",
                                                     forced, 1.0, 0.01));

                // moving pack
                p.body_acceleration = {0, 0};
                const double eps = 0.4, phi = 0.6, V = 3e-5;
                Solver s(p);
                const size_t n = s.nodes();
                std::vector<double> us(2 * n, 0.0);
                for (size_t m = 0; m < n; ++m)
                    us[2 * m] = V;
                s.set_node_kind(
                    std::vector<exchange::NodeKind>(n, exchange::NodeKind::PartiallySaturated));
                s.set_solid(std::vector<double>(n, eps), us);
                s.step();
                s.set_solid(std::vector<double>(n, eps), us); // steady: d(eps)/dt = 0
                s.step();
                const double k = p.permeability(eps);
                const double q_exact = -12 * V / (gap * gap) / (1 / k + 12 / (phi * gap * gap));
                const double f_exact = phi * p.viscosity * q_exact / k * dx * dx * p.thickness;
                const double q_pack = mean_flux_x(s);
                const double f_pack = s.total_hydro_force()[0] / double(n);
                res.metrics.push_back(Metric::within("moving pack: relative flux / exact",
                                                     q_pack / q_exact, 1.0, 0.01));
                res.metrics.push_back(Metric::within("moving pack: force on the solid / exact drag",
                                                     f_pack / f_exact, 1.0, 0.01));
                const double walls = s.force_on_cell_walls()[0] / double(n);
                res.metrics.push_back(Metric::at_most("moving pack: |solid + cell walls| / |solid|",
                                                      std::abs(f_pack + walls) / std::abs(f_pack),
                                                      1e-9));
                std::ostringstream os;
                os << "relative errors: empty cell " << k_free / k_hs - 1 << " / "
                   << k_pore / k_pore_exact - 1 << ", forced box " << forced - 1 << ", pack flux "
                   << q_pack / q_exact - 1 << ", force " << f_pack / f_exact - 1 << "; ";
                os << "h = 200 um, dx = 40 um: k (Stokes-free) " << k_free
                   << " m^2 vs h^2/12 = " << k_hs << "; pore liquid " << k_pore << " vs "
                   << k_pore_exact << "; pack eps 0.4 at " << V << " m/s: q " << q_pack
                   << " m/s (exact " << q_exact << "), force per node " << f_pack << " N (exact "
                   << f_exact << ")";
                res.notes.push_back(os.str());
                return res;
            }};
}

} // namespace mush::darcy::validation_cases

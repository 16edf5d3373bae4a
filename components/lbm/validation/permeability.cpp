// lbm.permeability: Stokes flow through a periodic square array of disks, each disk a set of
// partially saturated nodes (solid fraction from the covered cell area). A body force drives the
// liquid; at steady state the dimensionless drag F / (mu U) per unit length (F the force on one
// disk, U the superficial velocity, the mean over the whole cell) is compared with Sangani &
// Acrivos (1982), and its spread over tau = 0.6 ... 1.5 is measured with TRT.
//
// Sangani & Acrivos drive the flow by a mean pressure gradient G, so their F = G L^2 includes the
// "buoyancy" G (pi a^2) that the pressure ramp exerts on the disk. A body force G / rho on the
// liquid gives the same flow field but pushes only the liquid, so the force measured on the disk
// is G L^2 (1 - phi_fluid-weighted). The comparison therefore uses the pressure-gradient
// equivalent F = F_measured * N / sum_nodes (1 - B), B the PSM weight the body force is scaled by.
#include "lbm/geometry/disk.hpp"
#include "validation/cases.hpp"

#include <numbers>
#include <sstream>

namespace mush::lbm::validation_cases {

namespace {
struct DragResult {
    double k = 0; // F / (mu U)
    long steps = 0;
};

DragResult array_drag(size_t cell, double solid_fraction, double tau, CollisionModel model,
                      PsmWeighting weighting, SolidOperator op) {
    SolverParameters p = water_lattice(cell, cell, tau);
    p.collision = model;
    p.psm_weighting = weighting;
    p.solid_operator = op;
    p.edges = {Edge::Periodic, Edge::Periodic, Edge::Periodic, Edge::Periodic};
    Solver s(p);
    const double L = cell * p.dx;
    const double radius = L * std::sqrt(solid_fraction / std::numbers::pi);
    std::vector<double> eps(cell * cell, 0.0), us(2 * cell * cell, 0.0);
    add_disk({0.5 * L, 0.5 * L, radius, 0, 0, 0}, cell, cell, p.dx, true, true, eps, us);
    s.set_solid(eps, us);
    double liquid_weight = 0;
    for (double e : eps)
        liquid_weight += 1.0 - psm_weight(weighting, e, tau);
    const double buoyancy_factor = double(cell * cell) / liquid_weight;
    // Creeping flow: a body force that gives a lattice speed ~1e-4 at the Stokes drag scale.
    const double drag_guess = 4.0 * std::numbers::pi / std::max(1e-3, -0.5 * std::log(solid_fraction) - 0.738 + solid_fraction) + 30.0 * solid_fraction / std::pow(1.0 - std::sqrt(solid_fraction / (std::numbers::pi / 4)) + 0.05, 2.5);
    const double nu_lu = (tau - 0.5) / 3.0;
    const double g_lu = drag_guess * nu_lu * 1e-4 / (double(cell) * double(cell));
    s.set_body_acceleration(g_lu * s.units().acceleration_scale(), 0.0);
    DragResult r;
    double previous = 0;
    const long chunk = 500;
    for (int c = 0; c < 400; ++c) {
        s.run(chunk);
        r.steps += chunk;
        const auto v = s.velocity();
        double U = 0;
        for (size_t m = 0; m < cell * cell; ++m)
            U += v[2 * m];
        U /= double(cell * cell);
        const double F = s.total_hydro_force()[0] / p.thickness * buoyancy_factor; // N/m
        r.k = F / (p.viscosity * U);
        if (c > 2 && std::abs(r.k - previous) < 2e-7 * std::abs(r.k))
            break;
        previous = r.k;
    }
    s.check_health();
    return r;
}
} // namespace

mush::validation::Case permeability() {
    return {"lbm.permeability",
            "periodic square arrays of PSM disks: drag vs Sangani & Acrivos, tau dependence", [] {
                using mush::validation::Metric;
                mush::validation::CaseResult res;
                // 64 nodes per cell; 128 at phi = 0.6 so that the gap between disks keeps 16 nodes
                auto cell_for = [](double phi) -> size_t { return phi > 0.55 ? 128 : 64; };
                const size_t cell = 64;
                // Sangani & Acrivos (1982), square arrays, F / (mu U).
                const std::vector<std::pair<double, double>> reference = {
                    {0.1, 24.83}, {0.2, 51.53}, {0.3, 102.90}, {0.4, 217.89}, {0.5, 532.55},
                    {0.6, 1763.0}};
                std::ostringstream table;
                table << "cell " << cell << " x " << cell
                      << " nodes (128 x 128 at phi = 0.6), TRT Lambda=3/16 tau=1, Noble-Torczynski B, original operator; "
                         "phi: K (ref, error)";
                for (const auto& [phi, ref] : reference) {
                    const DragResult d = array_drag(cell_for(phi), phi, 1.0, CollisionModel::TRT,
                                                    PsmWeighting::NobleTorczynski,
                                                    SolidOperator::Original);
                    std::ostringstream name;
                    name << "F/(mu U), phi=" << phi;
                    res.metrics.push_back(Metric::within(name.str(), d.k, ref, 0.05 * ref));
                    table << "; " << phi << ": " << d.k << " (" << ref << ", "
                          << 100 * (d.k - ref) / ref << "%, " << d.steps << " steps)";
                }
                res.notes.push_back(table.str());
                // tau dependence at phi = 0.3
                double kmin = 1e300, kmax = 0;
                std::ostringstream taus;
                taus << "phi = 0.3, tau: K";
                for (double tau : {0.6, 0.8, 1.0, 1.25, 1.5}) {
                    const DragResult d = array_drag(cell, 0.3, tau, CollisionModel::TRT,
                                                    PsmWeighting::NobleTorczynski,
                                                    SolidOperator::Original);
                    kmin = std::min(kmin, d.k);
                    kmax = std::max(kmax, d.k);
                    taus << "; " << tau << ": " << d.k;
                }
                res.metrics.push_back(Metric::at_most("spread over tau 0.6-1.5, phi=0.3 (TRT)",
                                                      (kmax - kmin) / kmin, 0.05));
                res.notes.push_back(taus.str());
                return res;
            }};
}

} // namespace mush::lbm::validation_cases

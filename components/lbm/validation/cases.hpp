#pragma once
// Declarations of the LBM validation cases (one .cpp each) and what they share.
#include "common/validation.hpp"
#include "lbm/solver.hpp"

#include <cmath>

namespace mush::lbm::validation_cases {

mush::validation::Case poiseuille();
mush::validation::Case couette();
mush::validation::Case taylor_green();
mush::validation::Case permeability();
mush::validation::Case moving_disk();
mush::validation::Case cylinder_2d1();
mush::validation::Case hele_shaw();
mush::validation::Case mrt();

// Shared by the cases that run them with several collision operators.
// Body-force channel 4 x n between half-way walls, steady state: L2 relative velocity error.
double poiseuille_l2_error(size_t n, double magic, CollisionModel model, double tau);
// Taylor-Green vortex on n x n: relative error of the fitted decay rate.
double taylor_green_decay_error(size_t n, double tau, CollisionModel model);

// A water-like liquid on a 0.1 mm lattice with dt chosen to give relaxation time `tau`, so that
// the cases state their lattice set-up while the solver still sees SI.
inline SolverParameters water_lattice(size_t nx, size_t ny, double tau, double thickness = 1e-4) {
    SolverParameters p;
    p.nx = nx;
    p.ny = ny;
    p.dx = 1e-4;
    p.rho0 = 1000.0;
    p.viscosity = 1e-3;
    p.thickness = thickness;
    p.dt = Units::dt_for_tau(tau, p.dx, p.rho0, p.viscosity);
    p.warn = [](const std::string&) {};
    return p;
}

inline double observed_order(double coarse_error, double fine_error) {
    return std::log2(coarse_error / fine_error);
}

} // namespace mush::lbm::validation_cases

#pragma once
// Declarations of the darcy.* cases and the liquid they share (sample C's, Table 4).
#include "common/validation.hpp"
#include "darcy/solver.hpp"

namespace mush::darcy::validation_cases {

mush::validation::Case column();
mush::validation::Case pressure_diffusion();
mush::validation::Case moving_pack();
mush::validation::Case permeability();
mush::validation::Case hele_shaw();

inline Parameters sample_c_liquid(size_t nx, size_t ny) {
    Parameters p;
    p.nx = nx;
    p.ny = ny;
    p.dx = 40e-6;
    p.dt = 6.66e-4;
    p.viscosity = 1.7e-3;
    p.rho0 = 2787;
    p.thickness = 180e-6;
    return p;
}

} // namespace mush::darcy::validation_cases

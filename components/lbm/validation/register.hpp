#pragma once
// The LBM's `mush validate` cases: lbm.poiseuille, lbm.couette, lbm.taylor_green,
// lbm.permeability, lbm.moving_disk, lbm.cylinder_2d1. One file per case.
#include "common/validation.hpp"

namespace mush::lbm {

void register_validation(mush::validation::Registry& registry);

} // namespace mush::lbm

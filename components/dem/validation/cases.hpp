#pragma once
// One factory per validation case (each in its own file); register.cpp lists them.
#include "common/validation.hpp"

namespace mush::dem::cases {

mush::validation::Case normal_impact();
mush::validation::Case plastic_cycle();
mush::validation::Case oblique_impact();
mush::validation::Case rolling_decay();
mush::validation::Case clump_mass();
mush::validation::Case energy();
mush::validation::Case critical_state();
mush::validation::Case critical_state_paper_friction();
void add_generation_cases(mush::validation::Registry& r); // dem.generation.A-D

} // namespace mush::dem::cases

#pragma once
// The push plate of Fig. 1e-f: a rigid wall introduced below the sample, spanning a fraction of
// its width, moving up at a prescribed speed (30 um/s in the experiments).
#include "simulation.hpp"

namespace mush::dem {

// Adds the plate just below the lowest grain, from x_min_fraction to x_max_fraction of the
// grains' horizontal extent; returns its wall index.
int32_t add_push_plate(Simulation& sim, double x_min_fraction, double x_max_fraction,
                       double speed_m_per_s);
// Normal stress on a wall: sum of normal contact forces over its length, N/m.
double plate_stress(const Simulation& sim, int32_t wall);

} // namespace mush::dem

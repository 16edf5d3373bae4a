#pragma once
// The push plate of Fig. 1e-f: a rigid wall introduced below the sample, spanning a fraction of
// its width, moving up at a prescribed speed (30 um/s in the experiments).
#include "simulation.hpp"

namespace mush::dem {

// Adds the plate just below the lowest grain, from x_min_fraction to x_max_fraction of the
// grains' horizontal extent; returns its wall index. tilt_rad turns its face counter-clockwise
// (positive: the right end higher) about its higher end, which sits at the lowest grain's
// bottom, so no grain starts inside it; the lower end meets the pack only after travelling
// width * tan|tilt|. The plate is still driven along +y (a misaligned plate on a vertical
// actuator); |tilt| must stay under 0.4 rad (23 degrees).
int32_t add_push_plate(Simulation& sim, double x_min_fraction, double x_max_fraction,
                       double speed_m_per_s, double tilt_rad = 0.0);
// Normal stress on a wall: sum of normal contact forces over its length, N/m.
double plate_stress(const Simulation& sim, int32_t wall);

} // namespace mush::dem

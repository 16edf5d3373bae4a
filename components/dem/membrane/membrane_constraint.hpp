#pragma once
// The membrane constraint force of the paper (Fig. 1h-i): a membrane grain that moves outward
// receives F_N (0.25 F_y) pointing inward, normal to the line through its two chain neighbours.
// The chain is counter-clockwise, so the outward normal is the tangent turned clockwise.
#include "body/bodies.hpp"

#include <vector>

namespace mush::dem {

// Returns the sum of the constraint forces it applied (N): the membrane's net reaction on the
// sample, which holds the sample against the plate when the whole of it is pushed along.
// reference_velocity (m/s) is subtracted from each grain's velocity before the outward test:
// zero for the paper's constraint, the membrane's mean velocity for one that leaves a
// translation of the whole sample free.
Vec2 apply_membrane_constraint(const std::vector<int32_t>& chain_ccw, const Bodies& bodies,
                               double force_N, std::vector<Vec2>& body_force,
                               Vec2 reference_velocity = Vec2{0, 0});

} // namespace mush::dem

#pragma once
// Central-difference (leapfrog) update of translation and rotation, as PFC's cycle does it:
//   v(t + dt/2) = v(t - dt/2) + (F(t) + F_damp) / m dt,   x(t + dt) = x(t) + v(t + dt/2) dt
// (and the same for the angle with torque / inertia). PFC local damping: each component of the
// force and the torque loses alpha |F| against the sign of the current (half-step) velocity.
#include "body/bodies.hpp"

#include <vector>

namespace mush::dem {

// Returns the kinetic energy (J) at time t, from the mean of the two half-step velocities.
double central_difference_step(Bodies& bodies, const std::vector<Vec2>& force,
                               const std::vector<double>& torque, double dt,
                               double local_damping);

} // namespace mush::dem

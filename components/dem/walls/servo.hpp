#pragma once
// PFC's servo mechanism: each cycle the wall velocity along its inward normal is
//   v = G (sigma_target - sigma_measured),   G = alpha * L / (sum_c k_n,c * dt)
// (with L the length the stress acts on, so that one cycle closes a fraction alpha of the stress
// error), limited to the wall's maximum speed. With no contacts the wall advances at that speed.
#include "walls/wall.hpp"

#include <vector>

namespace mush::dem {

// Length over which a wall's stress is measured: the spacing of its span walls if set.
double stress_length(const Wall& w, const std::vector<Wall>& walls);
// Measured normal stress on the wall, N/m (compression positive).
double measured_stress(const Wall& w, const std::vector<Wall>& walls);
// Updates the velocity of every servo wall from its last measured contacts.
void update_servo_velocities(std::vector<Wall>& walls, double dt);

} // namespace mush::dem

#pragma once
// Rigid wall segments. A wall either moves with a prescribed velocity (the push plate) or is
// servo-controlled to a target stress (PFC's servo, walls/servo.hpp). Grains touch a wall from the
// side its inward normal points to; the wall never rotates.
#include "body/vec2.hpp"

#include <string>

namespace mush::dem {

enum class WallMode : int { Prescribed = 0, Servo = 1 };

struct Wall {
    std::string name;
    Vec2 a{0, 0}, b{0, 0};     // m, segment endpoints
    Vec2 velocity{0, 0};       // m/s
    // m, endpoint a where the wall was added to its simulation (Simulation::add_wall sets it;
    // a snapshot keeps it), so a run continued from a snapshot knows how far the plate has come.
    Vec2 a_placed{0, 0};
    WallMode mode = WallMode::Prescribed;
    Vec2 inward_normal{0, 1};  // unit normal pointing into the sample (servo motion axis)
    // Servo: target stress (N/m, 2D force per length), gain alpha (PFC: 0.5), speed limit (m/s),
    // and the two walls whose spacing is the length the stress is measured over (-1: own length).
    double target_stress = 0, servo_gain = 0.5, servo_max_speed = 1;
    int span_wall_a = -1, span_wall_b = -1;
    // Measured during the last force evaluation:
    Vec2 contact_force{0, 0};  // N, total force from circles on the wall
    int contact_count = 0;
    double contact_stiffness_sum = 0; // N/m, sum of the normal stiffnesses of its contacts

    double length() const { return (b - a).norm(); }
    Vec2 center() const { return 0.5 * (a + b); }
};

} // namespace mush::dem

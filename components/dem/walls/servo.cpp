#include "walls/servo.hpp"

#include <algorithm>
#include <cmath>

namespace mush::dem {

double stress_length(const Wall& w, const std::vector<Wall>& walls) {
    if (w.span_wall_a < 0 || w.span_wall_b < 0)
        return w.length();
    const Vec2 dir = (w.b - w.a).normalized();
    const Vec2 gap = walls[w.span_wall_b].center() - walls[w.span_wall_a].center();
    return std::fabs(gap.dot(dir));
}

double measured_stress(const Wall& w, const std::vector<Wall>& walls) {
    // Circles push the wall outward: the force on the wall against the inward normal.
    return -w.contact_force.dot(w.inward_normal) / stress_length(w, walls);
}

void update_servo_velocities(std::vector<Wall>& walls, double dt) {
    std::vector<double> speed(walls.size(), 0.0);
    for (size_t k = 0; k < walls.size(); ++k) {
        const Wall& w = walls[k];
        if (w.mode != WallMode::Servo)
            continue;
        const double L = stress_length(w, walls);
        double v = w.servo_max_speed;
        if (w.contact_stiffness_sum > 0) {
            const double gain = w.servo_gain * L / (w.contact_stiffness_sum * dt);
            v = gain * (w.target_stress - measured_stress(w, walls));
        }
        speed[k] = std::clamp(v, -w.servo_max_speed, w.servo_max_speed);
    }
    for (size_t k = 0; k < walls.size(); ++k)
        if (walls[k].mode == WallMode::Servo)
            walls[k].velocity = speed[k] * walls[k].inward_normal;
}

} // namespace mush::dem

#pragma once
// PFC's rolling-resistance linear model: effective radius R = R1 R2 / (R1 + R2) (a wall contact
// takes the circle's own radius, not half of it), rolling stiffness k_r = k_s R^2, moment
// increment -k_r * (relative rotation increment), limit mu_r R |F_n|.
#include <algorithm>
#include <cmath>

namespace mush::dem {

class RollingResistance {
  public:
    explicit RollingResistance(double coefficient) : mu_r_(coefficient) {}
    static double effective_radius(double r1, double r2) { return r1 * r2 / (r1 + r2); }
    // moment: the moment on the second body (N m); the first receives its negative.
    // relative_spin = omega_2 - omega_1 (rad/s).
    void update(double& moment, double relative_spin, double dt, double shear_stiffness,
                double effective_radius, double normal_force) const {
        if (mu_r_ <= 0) {
            moment = 0;
            return;
        }
        const double kr = shear_stiffness * effective_radius * effective_radius;
        moment -= kr * relative_spin * dt;
        const double limit = mu_r_ * effective_radius * std::fabs(normal_force);
        if (std::fabs(moment) > limit)
            moment = std::copysign(limit, moment);
    }
    double coefficient() const { return mu_r_; }

  private:
    double mu_r_;
};

} // namespace mush::dem

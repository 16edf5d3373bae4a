#pragma once
// Incremental tangential spring with a Coulomb limit (PFC's linear shear part): the shear force
// is a scalar along the contact's current tangent, so it turns with the contact frame by
// construction in 2D. dF_s = -k_s v_t dt, |F_s| <= mu F_n (sliding keeps |F_s| = mu F_n).
#include <algorithm>
#include <cmath>

namespace mush::dem {

class ShearCoulomb {
  public:
    ShearCoulomb(double stiffness_N_per_m, double friction) : ks_(stiffness_N_per_m), mu_(friction) {}
    // Updates the stored shear force (N) for a tangential relative velocity v_t (m/s) over dt.
    // Returns true when the contact slid this step.
    bool update(double& shear_force, double tangential_velocity, double dt,
                double normal_force) const {
        shear_force -= ks_ * tangential_velocity * dt;
        const double limit = mu_ * std::max(0.0, normal_force);
        if (std::fabs(shear_force) > limit) {
            shear_force = std::copysign(limit, shear_force);
            return true;
        }
        return false;
    }
    double stiffness() const { return ks_; }
    double friction() const { return mu_; }

  private:
    double ks_, mu_;
};

} // namespace mush::dem

#pragma once
// Linear elastic normal law F = k_n U (grain-wall contacts with k_n,g-w, membrane circles with
// k_n,mem, generation stage with 1e4 N/m; Table 3).
#include "contact/normal_law.hpp"

namespace mush::dem {

class LinearNormal final : public NormalLaw {
  public:
    explicit LinearNormal(double stiffness_N_per_m) : k_(stiffness_N_per_m) {}
    double force(double overlap, NormalHistory&) const override { return k_ * overlap; }
    double elastic_stiffness() const override { return k_; }
    double elastic_energy(double overlap, const NormalHistory&) const override {
        return 0.5 * k_ * overlap * overlap;
    }
    std::string name() const override { return "linear"; }

  private:
    double k_;
};

} // namespace mush::dem

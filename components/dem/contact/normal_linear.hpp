#pragma once
// Linear elastic normal law F = k_n max(0, U - U_ref) (grain-wall contacts with k_n,g-w, membrane
// circles with k_n,mem, generation stage with 1e4 N/m; Table 3). U_ref (the history's
// residual_overlap) is 0 except on the contacts of a membrane installed stress-free on the
// generated pack: there it is the overlap at installation (generate/sample.cpp).
#include "contact/normal_law.hpp"

#include <algorithm>

namespace mush::dem {

class LinearNormal final : public NormalLaw {
  public:
    explicit LinearNormal(double stiffness_N_per_m) : k_(stiffness_N_per_m) {}
    double force(double overlap, NormalHistory& h) const override {
        return overlap > h.residual_overlap ? k_ * (overlap - h.residual_overlap) : 0.0;
    }
    double elastic_stiffness() const override { return k_; }
    double elastic_energy(double overlap, const NormalHistory& h) const override {
        const double u = std::max(0.0, overlap - h.residual_overlap);
        return 0.5 * k_ * u * u;
    }
    std::string name() const override { return "linear"; }

  private:
    double k_;
};

} // namespace mush::dem

#pragma once
// The grain-grain normal law of the paper's Fig. 2a. Virgin loading is elastic (slope k_n,e) up to
// the yield point (U_y, F_y = k_n,e U_y), then plastic with slope k_n,p (no work hardening; the
// small slope keeps the contact stable). Unloading and reloading follow an elastic line of slope
// k_n,e through the unloading point, which meets zero force at the residual overlap U_res; the
// contact keeps U_res as its history. Written as
//     F = max(0, min(k_n,e (U - U_res), F_y + k_n,p (U - U_y)))
// where the envelope term is the plastic line; while loading on it, U_res moves so the elastic
// line passes through the current point.
#include "contact/normal_law.hpp"

namespace mush::dem {

class ElasticPlasticNormal final : public NormalLaw {
  public:
    // k_elastic, k_plastic in N/m; yield_overlap U_y in m (U_0 + dU_y in the paper).
    ElasticPlasticNormal(double k_elastic, double k_plastic, double yield_overlap);
    double force(double overlap, NormalHistory& history) const override;
    double elastic_stiffness() const override { return ke_; }
    double elastic_energy(double overlap, const NormalHistory& history) const override;
    std::string name() const override { return "elastic_plastic"; }
    double yield_overlap() const { return uy_; }
    double yield_force() const { return ke_ * uy_; }

  private:
    double ke_, kp_, uy_;
};

} // namespace mush::dem

#include "contact/normal_elastic_plastic.hpp"

#include "common/error.hpp"

#include <algorithm>
#include <string>

namespace mush::dem {

ElasticPlasticNormal::ElasticPlasticNormal(double k_elastic, double k_plastic,
                                           double yield_overlap)
    : ke_(k_elastic), kp_(k_plastic), uy_(yield_overlap) {
    if (!(ke_ > 0) || !(kp_ >= 0) || !(kp_ < ke_) || !(uy_ >= 0))
        throw InputError("elastic-plastic law needs k_n,e > 0, 0 <= k_n,p < k_n,e and U_y >= 0; "
                         "got k_n,e=" + std::to_string(ke_) + " N/m, k_n,p=" +
                         std::to_string(kp_) + " N/m, U_y=" + std::to_string(uy_) + " m");
}

double ElasticPlasticNormal::force(double overlap, NormalHistory& h) const {
    const double elastic = ke_ * (overlap - h.residual_overlap);
    const double envelope = ke_ * uy_ + kp_ * (overlap - uy_);
    if (elastic > envelope) {
        // Loading along the plastic line: the elastic unloading line moves with the point.
        h.residual_overlap = overlap - envelope / ke_;
        return envelope;
    }
    return std::max(0.0, elastic);
}

double ElasticPlasticNormal::elastic_energy(double overlap, const NormalHistory& h) const {
    const double u = std::max(0.0, overlap - h.residual_overlap);
    return 0.5 * ke_ * u * u;
}

} // namespace mush::dem

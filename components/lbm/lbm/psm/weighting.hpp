#pragma once
// Partially saturated method (Noble & Torczynski 1998): how much of a node's collision is the
// solid operator, as a function of its solid fraction eps and the relaxation time tau.
//   NobleTorczynski: B = eps (tau - 1/2) / ((1 - eps) + (tau - 1/2))  (the paper's choice,
//                    after Cook et al. 2004; makes B -> 1 smoothly and limits tau dependence)
//   SolidFraction:   B = eps
namespace mush::lbm {

enum class PsmWeighting { NobleTorczynski, SolidFraction };

inline double psm_weight(PsmWeighting kind, double eps, double tau) {
    if (kind == PsmWeighting::SolidFraction)
        return eps;
    const double t = tau - 0.5;
    return eps * t / ((1.0 - eps) + t);
}

} // namespace mush::lbm

#pragma once
// The solid collision operator Omega^s_i of the partially saturated method, three forms (as
// Rettinger & Ruede 2022 compare them). A node collides as
//   f_i <- f_i + (1 - B) Omega^fluid_i + B Omega^s_i
// and the momentum the solid takes per step is -sum_i B Omega^s_i c_i.
//   Original (Noble & Torczynski 1998): bounce-back of the non-equilibrium part,
//     Omega^s_i = [f_opp - f_opp^eq(rho, u)] - [f_i - f_i^eq(rho, u_s)]
//   Superposition: relax to the solid's equilibrium, superposed on the fluid's BGK,
//     Omega^s_i = f_i^eq(rho, u_s) - f_i + (1 - omega) [f_i - f_i^eq(rho, u)]
//   Modified (Holdych 2003): both equilibria at the solid velocity,
//     Omega^s_i = [f_opp - f_opp^eq(rho, u_s)] - [f_i - f_i^eq(rho, u_s)]
#include "lbm/d2q9.hpp"

namespace mush::lbm {

enum class SolidOperator { Original, Superposition, Modified };

inline namespace MUSH_LBM_ISA {

// feq: equilibrium at the fluid velocity; feq_s: at the solid velocity. omega = 1/tau.
// The form is a template argument so that the choice is made once, outside the node loop.
template <SolidOperator kind>
inline void solid_operator(const double f[d2q9::q], const double feq[d2q9::q],
                           const double feq_s[d2q9::q], double omega, double out[d2q9::q]) {
    using d2q9::opposite;
    using d2q9::q;
    if constexpr (kind == SolidOperator::Original) {
        #pragma GCC unroll 9
        for (int i = 0; i < q; ++i)
            out[i] = (f[opposite[i]] - feq[opposite[i]]) - (f[i] - feq_s[i]);
    } else if constexpr (kind == SolidOperator::Superposition) {
        #pragma GCC unroll 9
        for (int i = 0; i < q; ++i)
            out[i] = feq_s[i] - f[i] + (1.0 - omega) * (f[i] - feq[i]);
    } else {
        #pragma GCC unroll 9
        for (int i = 0; i < q; ++i)
            out[i] = (f[opposite[i]] - feq_s[opposite[i]]) - (f[i] - feq_s[i]);
    }
}

} // namespace MUSH_LBM_ISA
} // namespace mush::lbm

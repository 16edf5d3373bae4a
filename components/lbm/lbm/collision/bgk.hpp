#pragma once
// BGK (single relaxation time): Omega_i = -omega (f_i - f_i^eq), omega = 1/tau. With Guo forcing
// the source is weighted by (1 - omega/2) so that the viscous stress stays second-order accurate.
#include "lbm/d2q9.hpp"

namespace mush::lbm {
inline namespace MUSH_LBM_ISA {

struct BgkCollision {
    double omega = 1.0; // 1/tau

    static BgkCollision from_tau(double tau) { return {1.0 / tau}; }

    // delta[i] = Omega_i(f)
    inline void relax(const double f[d2q9::q], const double feq[d2q9::q],
                      double delta[d2q9::q]) const {
        #pragma GCC unroll 9
        for (int i = 0; i < d2q9::q; ++i)
            delta[i] = -omega * (f[i] - feq[i]);
    }
    // delta[i] += the forcing contribution of the Guo source S_i.
    inline void add_source(const double source[d2q9::q], double delta[d2q9::q]) const {
        const double k = 1.0 - 0.5 * omega;
        #pragma GCC unroll 9
        for (int i = 0; i < d2q9::q; ++i)
            delta[i] += k * source[i];
    }
};

} // namespace MUSH_LBM_ISA
} // namespace mush::lbm

#pragma once
// TRT (two relaxation times, Ginzburg): the parts of f symmetric and antisymmetric under
// c_i -> -c_i relax with omega+ (sets the viscosity) and omega-. The magic parameter
// Lambda = (1/omega+ - 1/2)(1/omega- - 1/2) fixes omega-; Lambda = 3/16 puts half-way bounce-back
// walls exactly half-way for Poiseuille flow whatever the viscosity, so that wall location and
// permeability do not depend on tau.
#include "lbm/d2q9.hpp"

namespace mush::lbm {
inline namespace MUSH_LBM_ISA {

struct TrtCollision {
    double omega_plus = 1.0;
    double omega_minus = 1.0;

    static TrtCollision from_tau(double tau, double magic) {
        const double tau_minus = magic / (tau - 0.5) + 0.5;
        return {1.0 / tau, 1.0 / tau_minus};
    }

    inline void relax(const double f[d2q9::q], const double feq[d2q9::q],
                      double delta[d2q9::q]) const {
        using d2q9::opposite;
        delta[0] = -omega_plus * (f[0] - feq[0]);
        #pragma GCC unroll 9
        for (int i = 1; i < d2q9::q; ++i) {
            const int o = opposite[i];
            const double sym = 0.5 * ((f[i] + f[o]) - (feq[i] + feq[o]));
            const double anti = 0.5 * ((f[i] - f[o]) - (feq[i] - feq[o]));
            delta[i] = -omega_plus * sym - omega_minus * anti;
        }
    }
    inline void add_source(const double source[d2q9::q], double delta[d2q9::q]) const {
        using d2q9::opposite;
        const double kp = 1.0 - 0.5 * omega_plus, km = 1.0 - 0.5 * omega_minus;
        delta[0] += kp * source[0];
        #pragma GCC unroll 9
        for (int i = 1; i < d2q9::q; ++i) {
            const int o = opposite[i];
            delta[i] += kp * 0.5 * (source[i] + source[o]) + km * 0.5 * (source[i] - source[o]);
        }
    }
};

} // namespace MUSH_LBM_ISA
} // namespace mush::lbm

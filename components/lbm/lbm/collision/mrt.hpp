#pragma once
// MRT (multiple relaxation times, Lallemand & Luo 2000): f - f^eq is taken to the orthogonal
// moment basis (rho, e, eps, j_x, q_x, j_y, q_y, p_xx, p_xy), each moment relaxes at its own
// rate, and the result is taken back with M^-1 = M^T D^-1 (the rows are orthogonal, D holds their
// squared norms). The stress moments relax at 1/tau (the viscosity); the energy e at s_e (the
// bulk viscosity, nu_bulk = c_s^2 (1/s_e - 1/2)); the energy square eps at s_eps; the momentum
// and energy flux j, q at s_q, set from the TRT magic parameter so that bounce-back walls sit
// half-way as with TRT (1/s_q - 1/2 = Lambda / (tau - 1/2)). With s_e = s_eps = 1/tau this is
// TRT exactly, and with s_q = 1/tau as well, BGK (tests/lbm/test_lbm_mrt.cpp). Guo's source
// gets (I - S/2) in moment space.
#include "lbm/d2q9.hpp"

namespace mush::lbm {
inline namespace MUSH_LBM_ISA {

struct MrtCollision {
    // Rates per moment, in basis order, each divided by the row's squared norm.
    double relax_over_norm[d2q9::q];
    double source_over_norm[d2q9::q]; // (1 - s/2) / norm

    static MrtCollision from_rates(double s_nu, double s_e, double s_eps, double s_q) {
        const double s[d2q9::q] = {1.0, s_e, s_eps, s_q, s_q, s_q, s_q, s_nu, s_nu};
        MrtCollision c{};
        for (int k = 0; k < d2q9::q; ++k) {
            c.relax_over_norm[k] = s[k] / norm[k];
            c.source_over_norm[k] = (1.0 - 0.5 * s[k]) / norm[k];
        }
        return c;
    }
    static MrtCollision from_tau(double tau, double magic, double s_e, double s_eps) {
        const double s_q = 1.0 / (magic / (tau - 0.5) + 0.5);
        return from_rates(1.0 / tau, s_e, s_eps, s_q);
    }

    inline void relax(const double f[d2q9::q], const double feq[d2q9::q],
                      double delta[d2q9::q]) const {
        double d[d2q9::q];
#pragma GCC unroll 9
        for (int i = 0; i < d2q9::q; ++i)
            d[i] = feq[i] - f[i];
        apply(d, relax_over_norm, delta, false);
    }
    inline void add_source(const double source[d2q9::q], double delta[d2q9::q]) const {
        apply(source, source_over_norm, delta, true);
    }

  private:
    static constexpr double norm[d2q9::q] = {9, 36, 36, 6, 12, 6, 12, 4, 4};

    // out (=, or += when accumulate) M^T diag(w) M v: the moments of v, weighted, taken back.
    static inline void apply(const double v[d2q9::q], const double w[d2q9::q],
                             double out[d2q9::q], bool accumulate) {
        // The moments of v (rows of M), the rest density first.
        const double s14 = v[1] + v[2] + v[3] + v[4], s58 = v[5] + v[6] + v[7] + v[8];
        const double m0 = w[0] * (v[0] + s14 + s58);
        const double m1 = w[1] * (-4.0 * v[0] - s14 + 2.0 * s58);
        const double m2 = w[2] * (4.0 * v[0] - 2.0 * s14 + s58);
        const double ex = v[5] - v[6] - v[7] + v[8], ey = v[5] + v[6] - v[7] - v[8];
        const double m3 = w[3] * (v[1] - v[3] + ex);
        const double m4 = w[4] * (-2.0 * (v[1] - v[3]) + ex);
        const double m5 = w[5] * (v[2] - v[4] + ey);
        const double m6 = w[6] * (-2.0 * (v[2] - v[4]) + ey);
        const double m7 = w[7] * (v[1] - v[2] + v[3] - v[4]);
        const double m8 = w[8] * (v[5] - v[6] + v[7] - v[8]);
        // Back with M^T.
        const double a = m0 - m1 - 2.0 * m2; // common to the axis directions
        const double b = m0 + 2.0 * m1 + m2; // common to the diagonals
        double r[d2q9::q];
        r[0] = m0 - 4.0 * m1 + 4.0 * m2;
        r[1] = a + m3 - 2.0 * m4 + m7;
        r[2] = a + m5 - 2.0 * m6 - m7;
        r[3] = a - m3 + 2.0 * m4 + m7;
        r[4] = a - m5 + 2.0 * m6 - m7;
        r[5] = b + m3 + m4 + m5 + m6 + m8;
        r[6] = b - m3 - m4 + m5 + m6 - m8;
        r[7] = b - m3 - m4 - m5 - m6 + m8;
        r[8] = b + m3 + m4 - m5 - m6 - m8;
#pragma GCC unroll 9
        for (int i = 0; i < d2q9::q; ++i)
            out[i] = accumulate ? out[i] + r[i] : r[i];
    }
};

} // namespace MUSH_LBM_ISA
} // namespace mush::lbm

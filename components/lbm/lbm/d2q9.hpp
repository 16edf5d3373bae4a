#pragma once
// The D2Q9 lattice: velocities, weights, opposite directions and the second-order equilibrium.
// Direction order: 0 rest, 1 E, 2 N, 3 W, 4 S, 5 NE, 6 NW, 7 SW, 8 SE (as Krueger et al. 2017).
#include "lbm/isa.hpp"

#include <array>

namespace mush::lbm {
inline namespace MUSH_LBM_ISA {
namespace d2q9 {

inline constexpr int q = 9;
inline constexpr std::array<int, q> cx = {0, 1, 0, -1, 0, 1, -1, -1, 1};
inline constexpr std::array<int, q> cy = {0, 0, 1, 0, -1, 1, 1, -1, -1};
inline constexpr std::array<int, q> opposite = {0, 3, 4, 1, 2, 7, 8, 5, 6};
inline constexpr std::array<double, q> w = {4.0 / 9,  1.0 / 9,  1.0 / 9,  1.0 / 9, 1.0 / 9,
                                            1.0 / 36, 1.0 / 36, 1.0 / 36, 1.0 / 36};
inline constexpr double cs2 = 1.0 / 3.0; // lattice speed of sound squared

// Second-order equilibrium f_i^eq(rho, u) for all nine directions (lattice units).
inline void equilibrium(double rho, double ux, double uy, double feq[q]) {
    const double usq = 1.5 * (ux * ux + uy * uy);
    #pragma GCC unroll 9
    for (int i = 0; i < q; ++i) {
        const double cu = 3.0 * (cx[i] * ux + cy[i] * uy);
        feq[i] = w[i] * rho * (1.0 + cu + 0.5 * cu * cu - usq);
    }
}

// The same equilibrium minus the weights, h_i^eq = f_i^eq - w_i, from the density deviation
// drho = rho - 1. The lattice stores h = f - w (see lattice.hpp).
// `rho_u` is the density that multiplies the velocity terms: rho for the standard (compressible)
// equilibrium, 1 (= rho0) for He & Luo's (1997) incompressible one.
inline void equilibrium_deviation(double drho, double rho_u, double ux, double uy, double heq[q]) {
    const double usq = 1.5 * (ux * ux + uy * uy);
#pragma GCC unroll 9
    for (int i = 0; i < q; ++i) {
        const double cu = 3.0 * (cx[i] * ux + cy[i] * uy);
        heq[i] = w[i] * (drho + rho_u * (cu + 0.5 * cu * cu - usq));
    }
}
inline void equilibrium_deviation(double drho, double ux, double uy, double heq[q]) {
    const double rho = 1.0 + drho;
    const double usq = 1.5 * (ux * ux + uy * uy);
    #pragma GCC unroll 9
    for (int i = 0; i < q; ++i) {
        const double cu = 3.0 * (cx[i] * ux + cy[i] * uy);
        heq[i] = w[i] * (drho + rho * (cu + 0.5 * cu * cu - usq));
    }
}

} // namespace d2q9
} // namespace MUSH_LBM_ISA
} // namespace mush::lbm

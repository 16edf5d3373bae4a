#pragma once
// Moving half-way bounce-back (Ladd 1994): a population that hits a wall moving with u_w comes
// back carrying the wall's momentum,
//   f_i(x, t+1) = f_opp(i)^*(x, t) + 6 w_i rho_w (c_i . u_w),
// where x is the fluid node and c_i points from the wall into the fluid. The wall's density
// rho_w is rho0 (Kruger et al. 2017, section 5.3.3, allow it for rho(x)): then the terms of a
// sliding wall cancel exactly wherever its links do, also where it ends against a wall at rest.
// With the fluid node's rho(x) they cancel only pairwise at one node; at the two ends of a lid
// they are weighted by two densities and the liquid's mass drifted (the standalone lid-driven
// channel, 64 x 64, lid 3 mm/s: +0.45% of the mass and a mean pressure change climbing from
// 0.004 to 0.016 Pa over 10,000 steps, never steady). The same rule with u_w set to an inflow
// profile is a velocity inlet.
#include "lbm/d2q9.hpp"

namespace mush::lbm {

// The term 6 w_i rho0 (c_i . u_w) in lattice units (rho0 = 1), u_w in lattice units.
inline double moving_wall_coefficient(int i, double uwx, double uwy) {
    return 6.0 * d2q9::w[i] * (d2q9::cx[i] * uwx + d2q9::cy[i] * uwy);
}

} // namespace mush::lbm

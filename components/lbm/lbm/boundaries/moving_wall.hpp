#pragma once
// Moving half-way bounce-back (Ladd 1994): a population that hits a wall moving with u_w comes
// back carrying the wall's momentum,
//   f_i(x, t+1) = f_opp(i)^*(x, t) + 6 w_i rho(x) (c_i . u_w),
// where x is the fluid node and c_i points from the wall into the fluid. rho(x) is the fluid
// node's density, so the two diagonal links of a node on a tangentially moving flat wall cancel
// and a closed box with sliding walls keeps its mass to round-off. The same rule with u_w set to
// an inflow profile is a velocity inlet.
#include "lbm/d2q9.hpp"

namespace mush::lbm {

// The coefficient that multiplies rho(x): 6 w_i (c_i . u_w), u_w in lattice units.
inline double moving_wall_coefficient(int i, double uwx, double uwy) {
    return 6.0 * d2q9::w[i] * (d2q9::cx[i] * uwx + d2q9::cy[i] * uwy);
}

} // namespace mush::lbm

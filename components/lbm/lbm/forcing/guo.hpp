#pragma once
// Guo, Zheng & Shi (2002) forcing: a body force density F shifts the velocity that enters the
// equilibrium by F/(2 rho) and adds the source
//   S_i = w_i [ (c_i - u)/c_s^2 + (c_i . u) c_i / c_s^4 ] . F
// which the collision operator weights by (1 - omega/2) (see collision/*.hpp).
#include "lbm/d2q9.hpp"

namespace mush::lbm {
inline namespace MUSH_LBM_ISA {
namespace guo {

inline void source(double ux, double uy, double fx, double fy, double s[d2q9::q]) {
    using namespace d2q9;
    const double uf = ux * fx + uy * fy;
    #pragma GCC unroll 9
    for (int i = 0; i < q; ++i) {
        const double cu = cx[i] * ux + cy[i] * uy;
        const double cf = cx[i] * fx + cy[i] * fy;
        s[i] = w[i] * (3.0 * (cf - uf) + 9.0 * cu * cf);
    }
}

} // namespace guo
} // namespace MUSH_LBM_ISA
} // namespace mush::lbm

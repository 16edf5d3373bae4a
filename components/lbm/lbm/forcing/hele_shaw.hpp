#pragma once
// Through-thickness wall friction of a liquid layer h thick between two plates (Hele-Shaw): the
// depth-averaged plane Poiseuille profile between the cell's glass walls gives a force per unit
// volume -12 mu u / h^2 on the in-plane flow, i.e. a relaxation of the liquid's momentum at the
// rate alpha = 12 nu / h^2 (1/s), in lattice units a = 12 nu dt / h^2 per step.
//
// Integrated exactly over the step, not explicitly: with the Guo force F (momentum added per step)
// and j the momentum the collision sees, the linear ODE dj/dt = -alpha j + rho g has over one step
//   F = phi(a) (rho g - a j),   phi(a) = (1 - exp(-a)) / a
// so that a uniform flow decays by exactly exp(-a) per step and a uniformly forced one reaches
// exactly g / alpha, for any a (no stability limit on 12 nu dt / h^2). The velocity that enters
// the equilibrium stays Guo's u = (j + F/2) / rho with this F (forcing/guo.hpp), so the velocity
// moment, the source and the read-out all use one force. In a sheared flow the step's viscous
// balance then carries phi / (1 - phi a / 2) = 1 - a^2/12 + O(a^3) of the force (0.12% at the
// paper's a = 0.12; docs/lbm.md).
//
// At a partially saturated node of PSM weight B the liquid's collision carries (1 - B) of the node,
// so its momentum relaxes at (1 - B) a: F_l = phi((1 - B) a) (rho g - a j) is the liquid's force
// and the node gains (1 - B) F_l of it, as it gains (1 - B) rho g of a body force (kernel.hpp).
#include "lbm/isa.hpp"

#include <cmath>

// In the inline namespace MUSH_LBM_ISA like everything the hot loop inlines (lbm/isa.hpp).
namespace mush::lbm {
inline namespace MUSH_LBM_ISA {
namespace hele_shaw {

// a = 12 nu dt / h^2 per step (0 when the gap is 0: no friction).
inline double lattice_rate(double kinematic_viscosity_m2_s, double dt_s, double gap_m) {
    return gap_m > 0 ? 12.0 * kinematic_viscosity_m2_s * dt_s / (gap_m * gap_m) : 0.0;
}

// phi(a) = (1 - exp(-a)) / a, 1 at a = 0 (series below 1e-8, where the quotient loses digits).
inline double step_factor(double a) {
    return a > 1e-8 ? -std::expm1(-a) / a : 1.0 - 0.5 * a;
}

// Turns a body force (fx, fy: rho g, lattice momentum per step) into the exactly integrated body
// force plus friction, for momentum (jx, jy), friction rate a and the step factor phi of the rate
// the momentum relaxes at (phi(a) in liquid, phi((1 - B) a) at a partially saturated node).
inline void add_friction(double a, double phi, double jx, double jy, double& fx, double& fy) {
    fx = phi * (fx - a * jx);
    fy = phi * (fy - a * jy);
}

} // namespace hele_shaw
} // namespace MUSH_LBM_ISA
} // namespace mush::lbm

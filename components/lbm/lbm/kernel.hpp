#pragma once
// The fused pull stream-and-collide loop over one contiguous run of active nodes of a row.
// Every choice (collision operator, PSM or not, forcing or not, solid operator form) is a template
// argument: the solver picks the instantiation per run, outside the node loop, so the loop body
// has no branches. Walls were turned into ordinary pulled populations beforehand (see
// boundaries/bounce_back.hpp), and edges into ghost copies (periodic.hpp, outflow.hpp).
#include "lbm/d2q9.hpp"
#include "lbm/forcing/guo.hpp"
#include "lbm/forcing/hele_shaw.hpp"
#include "lbm/psm/solid_operator.hpp"
#include "lbm/sweep.hpp"

#include <cstddef>

namespace mush::lbm {

inline namespace MUSH_LBM_ISA {

// Nodes p in [p0, p1) (padded indices); m = p + interior_shift is the row-major interior index.
template <class Collision, bool kPsm, bool kForce, SolidOperator kOp, bool kIncompressible>
void stream_collide_run(const Collision& col, const KernelArrays& a, size_t p0, size_t p1,
                        long interior_shift) {
    using d2q9::q;
    const long s = a.stride;
    const double* __restrict s0 = a.src[0];
    const double* __restrict s1 = a.src[1] - 1;
    const double* __restrict s2 = a.src[2] - s;
    const double* __restrict s3 = a.src[3] + 1;
    const double* __restrict s4 = a.src[4] + s;
    const double* __restrict s5 = a.src[5] - 1 - s;
    const double* __restrict s6 = a.src[6] + 1 - s;
    const double* __restrict s7 = a.src[7] + 1 + s;
    const double* __restrict s8 = a.src[8] - 1 + s;
    double* __restrict d0 = a.dst[0];
    double* __restrict d1 = a.dst[1];
    double* __restrict d2 = a.dst[2];
    double* __restrict d3 = a.dst[3];
    double* __restrict d4 = a.dst[4];
    double* __restrict d5 = a.dst[5];
    double* __restrict d6 = a.dst[6];
    double* __restrict d7 = a.dst[7];
    double* __restrict d8 = a.dst[8];
    // Everything the loop reads is hoisted into locals so that the compiler sees no aliasing and
    // vectorises along the row.
    const double* __restrict weight_b = a.weight_b + interior_shift;
    const double* __restrict solid_ux = a.solid_ux + interior_shift;
    const double* __restrict solid_uy = a.solid_uy + interior_shift;
    double* __restrict force_x = a.force_x + interior_shift;
    double* __restrict force_y = a.force_y + interior_shift;
    const double gx = a.gx, gy = a.gy, omega = a.omega;
    const double hs = a.hele_shaw, hs_phi = a.hele_shaw_phi;
    const double* __restrict hs_phi_b = a.hele_shaw_phi_b + interior_shift;
    const Collision c = col;

    // The node loop, with the Hele-Shaw friction on or off as a compile-time choice: a branch
    // on it inside the loop kept the whole forced loop scalar, 2.7x slower on bench_lbm
    // (session 8). phi((1 - B) a) = -expm1(-(1 - B) a) / ((1 - B) a) of a partially saturated
    // node comes from an array the solver fills with B, as GCC cannot vectorise expm1.
    const auto loop = [&]<bool kHeleShaw>() {
#pragma GCC ivdep
        for (size_t p = p0; p < p1; ++p) {
            double f[q] = {s0[p], s1[p], s2[p], s3[p], s4[p], s5[p], s6[p], s7[p], s8[p]};
            // f holds h = f - w: its sum is rho - 1
            const double drho = f[0] + f[1] + f[2] + f[3] + f[4] + f[5] + f[6] + f[7] + f[8];
            const double rho = 1.0 + drho;
            const double jx = f[1] - f[3] + f[5] - f[6] - f[7] + f[8];
            const double jy = f[2] - f[4] + f[5] + f[6] - f[7] - f[8];
            // He & Luo's incompressible model: momentum and stress carry rho0 (= 1), not rho
            const double rho_u = kIncompressible ? 1.0 : rho;
            const double inv_rho = kIncompressible ? 1.0 : 1.0 / rho;
            double b = 0.0;
            if constexpr (kPsm)
                b = weight_b[p];
            // The liquid's force over the step, F_l (lattice momentum per step; with the
            // Hele-Shaw friction integrated exactly at the node's rate (1 - B) a). The node
            // collides as (1 - B) x [a whole Guo step with F_l] + B x the solid operator, so it
            // gains (1 - B) F_l: the velocity shift and the source both carry F_l, and the
            // (1 - B) weight is on both.
            double fx = 0.0, fy = 0.0;
            if constexpr (kForce) {
                fx = rho_u * gx;
                fy = rho_u * gy;
                if constexpr (kHeleShaw)
                    hele_shaw::add_friction(hs, kPsm ? hs_phi_b[p] : hs_phi, jx, jy, fx, fy);
            }
            const double ux = (jx + 0.5 * fx) * inv_rho;
            const double uy = (jy + 0.5 * fy) * inv_rho;
            double feq[q], delta[q];
            d2q9::equilibrium_deviation(drho, rho_u, ux, uy, feq);
            c.relax(f, feq, delta);
            if constexpr (kPsm) {
#pragma GCC unroll 9
                for (int i = 0; i < q; ++i)
                    delta[i] *= (1.0 - b);
            }
            if constexpr (kForce) {
                double src[q];
                guo::source(ux, uy, (1.0 - b) * fx, (1.0 - b) * fy, src);
                c.add_source(src, delta);
            }
            if constexpr (kPsm) {
                double feq_s[q], omega_s[q];
                d2q9::equilibrium_deviation(drho, rho_u, solid_ux[p], solid_uy[p], feq_s);
                if constexpr (kForce) {
                    // The solid operator sees the liquid at its unshifted velocity j / rho: at
                    // Guo's shifted one the exchange would be B (rho u_s - j + F_l / 2), a grain
                    // moving with the liquid pushed along by half the force on the liquid.
                    double feq_j[q];
                    d2q9::equilibrium_deviation(drho, rho_u, jx * inv_rho, jy * inv_rho, feq_j);
                    solid_operator<kOp>(f, feq_j, feq_s, omega, omega_s);
                } else {
                    solid_operator<kOp>(f, feq, feq_s, omega, omega_s);
                }
                double px = 0.0, py = 0.0;
#pragma GCC unroll 9
                for (int i = 0; i < q; ++i) {
                    const double t = b * omega_s[i];
                    delta[i] += t;
                    px += t * d2q9::cx[i];
                    py += t * d2q9::cy[i];
                }
                force_x[p] = -px;
                force_y[p] = -py;
            }
            d0[p] = f[0] + delta[0];
            d1[p] = f[1] + delta[1];
            d2[p] = f[2] + delta[2];
            d3[p] = f[3] + delta[3];
            d4[p] = f[4] + delta[4];
            d5[p] = f[5] + delta[5];
            d6[p] = f[6] + delta[6];
            d7[p] = f[7] + delta[7];
            d8[p] = f[8] + delta[8];
        }
    };
    if constexpr (kForce) {
        if (hs > 0.0) {
            loop.template operator()<true>();
            return;
        }
    }
    loop.template operator()<false>();
}

} // namespace MUSH_LBM_ISA
} // namespace mush::lbm

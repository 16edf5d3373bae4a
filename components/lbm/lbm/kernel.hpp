#pragma once
// The fused pull stream-and-collide loop over one contiguous run of active nodes of a row.
// Every choice (collision operator, PSM or not, forcing or not, solid operator form) is a template
// argument: the solver picks the instantiation per run, outside the node loop, so the loop body
// has no branches. Walls were turned into ordinary pulled populations beforehand (see
// boundaries/bounce_back.hpp), and edges into ghost copies (periodic.hpp, outflow.hpp).
#include "lbm/d2q9.hpp"
#include "lbm/forcing/guo.hpp"
#include "lbm/psm/solid_operator.hpp"

#include <cstddef>

namespace mush::lbm {

struct KernelArrays {
    const double* src[d2q9::q]; // padded, current populations
    double* dst[d2q9::q];       // padded, next populations
    // Row-major interior arrays [ny*nx]:
    const double* weight_b = nullptr;  // PSM weight B per node
    const double* solid_ux = nullptr;  // lattice units
    const double* solid_uy = nullptr;
    double* force_x = nullptr;         // momentum taken by the solid per step, lattice units
    double* force_y = nullptr;
    double gx = 0, gy = 0;             // body acceleration, lattice units
    double omega = 1;                  // 1/tau (for the superposition operator)
    long stride = 0;                   // padded row length
};

// Nodes p in [p0, p1) (padded indices); m = p + interior_shift is the row-major interior index.
template <class Collision, bool kPsm, bool kForce, SolidOperator kOp>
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
    double* __restrict d[q];
    for (int i = 0; i < q; ++i)
        d[i] = a.dst[i];

#pragma omp simd
    for (size_t p = p0; p < p1; ++p) {
        double f[q] = {s0[p], s1[p], s2[p], s3[p], s4[p], s5[p], s6[p], s7[p], s8[p]};
        // f holds h = f - w: its sum is rho - 1
        const double drho = f[0] + f[1] + f[2] + f[3] + f[4] + f[5] + f[6] + f[7] + f[8];
        const double rho = 1.0 + drho;
        const double jx = f[1] - f[3] + f[5] - f[6] - f[7] + f[8];
        const double jy = f[2] - f[4] + f[5] + f[6] - f[7] - f[8];
        const double inv_rho = 1.0 / rho;
        double b = 0.0;
        long m = 0;
        if constexpr (kPsm) {
            m = static_cast<long>(p) + interior_shift;
            b = a.weight_b[m];
        }
        double fx = 0.0, fy = 0.0;
        if constexpr (kForce) {
            fx = (1.0 - b) * rho * a.gx;
            fy = (1.0 - b) * rho * a.gy;
        }
        const double ux = (jx + 0.5 * fx) * inv_rho;
        const double uy = (jy + 0.5 * fy) * inv_rho;
        double feq[q], delta[q];
        d2q9::equilibrium_deviation(drho, ux, uy, feq);
        col.relax(f, feq, delta);
        if constexpr (kPsm) {
            for (int i = 0; i < q; ++i)
                delta[i] *= (1.0 - b);
        }
        if constexpr (kForce) {
            double src[q];
            guo::source(ux, uy, fx, fy, src);
            col.add_source(src, delta);
        }
        if constexpr (kPsm) {
            double feq_s[q], omega_s[q];
            d2q9::equilibrium_deviation(drho, a.solid_ux[m], a.solid_uy[m], feq_s);
            solid_operator<kOp>(f, feq, feq_s, a.omega, omega_s);
            double px = 0.0, py = 0.0;
            for (int i = 0; i < q; ++i) {
                const double t = b * omega_s[i];
                delta[i] += t;
                px += t * d2q9::cx[i];
                py += t * d2q9::cy[i];
            }
            a.force_x[m] = -px;
            a.force_y[m] = -py;
        }
        for (int i = 0; i < q; ++i)
            d[i][p] = f[i] + delta[i];
    }
}

} // namespace mush::lbm

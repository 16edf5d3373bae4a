#pragma once
// One time step's sweep over the active nodes, row by row, as plain data, so that the loop can be
// compiled for more than one instruction set (sweep_generic.cpp, sweep_avx2.cpp) and chosen at run
// time. The solver fills a SweepSetup; sweep() runs it.
#include "lbm/psm/solid_operator.hpp"

#include <cstddef>
#include <cstdint>

namespace mush::lbm {

struct KernelArrays {
    const double* src[9]; // padded, current populations (h = f - w)
    double* dst[9];       // padded, next populations
    // Row-major interior arrays [ny*nx]:
    const double* weight_b = nullptr; // PSM weight B per node
    const double* solid_ux = nullptr; // lattice units
    const double* solid_uy = nullptr;
    double* force_x = nullptr; // momentum taken by the solid per step, lattice units
    double* force_y = nullptr;
    double gx = 0, gy = 0; // body acceleration, lattice units
    // Hele-Shaw wall friction (forcing/hele_shaw.hpp): rate a per step, phi(a) at B = 0, and
    // per node phi((1 - B) a) (not read when the friction is off)
    double hele_shaw = 0, hele_shaw_phi = 1;
    const double* hele_shaw_phi_b = nullptr;
    double omega = 1;      // 1/tau (for the superposition operator)
    long stride = 0;       // padded row length
};

// A contiguous run of active nodes in one row: padded indices [p0, p1).
struct SweepRun {
    uint32_t p0, p1;
    bool psm;
};

struct SweepSetup {
    KernelArrays arrays;
    const SweepRun* runs = nullptr;
    const uint32_t* row_first_run = nullptr; // runs of row y: [row_first_run[y], [y + 1])
    long nx = 0, ny = 0;
    bool trt = true;
    bool mrt = false; // wins over trt
    double tau = 1.0, trt_magic = 3.0 / 16.0;
    double mrt_s_e = 1.64, mrt_s_eps = 1.54;
    SolidOperator solid_operator = SolidOperator::Original;
    bool force = false;
    bool incompressible = false; // He & Luo equilibrium
    bool parallel = true; // use the OpenMP team
};

void sweep_generic(const SweepSetup& s);
void sweep_avx2(const SweepSetup& s);
void sweep_avx512(const SweepSetup& s);
bool cpu_has_avx2();
bool cpu_has_avx512();

} // namespace mush::lbm

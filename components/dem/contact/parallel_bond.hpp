#pragma once
// PFC's parallel bond between two circles (used for the membrane, Table 3): a beam of radius
// R_b = lambda * min(R1, R2), cross-section A = 2 R_b t and second moment I = (2/3) R_b^3 t in 2D,
// acting in parallel with the contact. Its forces grow incrementally from zero at installation:
//   dF_n = -k_n,bond A (v_rel . n) dt   (compression positive, as for contacts)
//   dF_s = -k_s,bond A (v_rel . t) dt,  dM = -k_n,bond I (omega_2 - omega_1) dt.
// It breaks when the tensile stress -F_n/A + |M| R_b / I exceeds the tensile strength, or the
// shear stress |F_s| / A exceeds the shear strength.
#include <cstdint>

namespace mush::dem {

struct ParallelBondParameters {
    double normal_stiffness_per_area = 13;   // N/m^3 (Table 3 k_n,bond, per metre of thickness)
    double kappa = 2;                        // normal-to-shear stiffness ratio
    double radius_multiplier = 0.5;          // lambda
    double tensile_strength = 2e10;          // Pa
    double shear_strength = 1e10;            // Pa
};

struct ParallelBond {
    int32_t circle_a = -1, circle_b = -1;
    double radius = 0;        // m, R_b
    double normal_force = 0;  // N, compression positive
    double shear_force = 0;   // N, along the tangent perp(n)
    double moment = 0;        // N m, on body b (a receives its negative)
    bool broken = false;
};

// Geometry of the bond beam for circles of radii r1, r2 and out-of-plane depth t (the
// Simulation gives 1 m, PFC2D's, whatever dem.thickness is).
struct BondSection {
    double radius, area, second_moment;
};
BondSection bond_section(const ParallelBondParameters& p, double r1, double r2, double thickness);

// Advances one bond by dt. Returns true if it broke during this update.
bool update_parallel_bond(ParallelBond& bond, const ParallelBondParameters& p,
                          const BondSection& s, double normal_velocity,
                          double tangential_velocity, double relative_spin, double dt);

} // namespace mush::dem

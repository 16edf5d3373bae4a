#include "contact/parallel_bond.hpp"

#include <algorithm>
#include <cmath>

namespace mush::dem {

BondSection bond_section(const ParallelBondParameters& p, double r1, double r2,
                         double thickness) {
    BondSection s;
    s.radius = p.radius_multiplier * std::min(r1, r2);
    s.area = 2 * s.radius * thickness;
    s.second_moment = 2.0 / 3.0 * s.radius * s.radius * s.radius * thickness;
    return s;
}

bool update_parallel_bond(ParallelBond& b, const ParallelBondParameters& p, const BondSection& s,
                          double normal_velocity, double tangential_velocity,
                          double relative_spin, double dt) {
    if (b.broken)
        return false;
    const double kn = p.normal_stiffness_per_area, ks = kn / p.kappa;
    b.normal_force -= kn * s.area * normal_velocity * dt;
    b.shear_force -= ks * s.area * tangential_velocity * dt;
    b.moment -= kn * s.second_moment * relative_spin * dt;
    const double tensile = -b.normal_force / s.area + std::fabs(b.moment) * s.radius / s.second_moment;
    const double shear = std::fabs(b.shear_force) / s.area;
    if (tensile > p.tensile_strength || shear > p.shear_strength) {
        b.broken = true;
        b.normal_force = b.shear_force = b.moment = 0;
        return true;
    }
    return false;
}

} // namespace mush::dem

#pragma once
// Physical <-> lattice units. The liquid is given in SI (lattice spacing dx, time step dt, density
// rho0, dynamic viscosity mu, out-of-plane thickness t); the LBM works with dx = dt = rho0 = 1.
// The relaxation time follows: tau = 3 nu dt / dx^2 + 1/2 with nu = mu / rho0.
#include <string>

namespace mush::lbm {

struct Units {
    double dx = 0;        // m
    double dt = 0;        // s
    double rho0 = 0;      // kg/m^3, the density at lattice density 1 (Eq. 10's rho_0)
    double viscosity = 0; // dynamic viscosity mu, Pa s
    double thickness = 0; // out-of-plane thickness t, m (forces are per node for this depth)

    // Validates and builds. Throws InputError when a value is not positive or tau <= 1/2 (the
    // message gives dx, dt, nu and the tau they produce, and the largest dt that would work).
    static Units from_physical(double dx_m, double dt_s, double rho0_kg_m3, double mu_pa_s,
                               double thickness_m);
    // The time step that gives relaxation time `tau` for this dx, rho0, mu.
    static double dt_for_tau(double tau, double dx_m, double rho0_kg_m3, double mu_pa_s);

    double kinematic_viscosity() const { return viscosity / rho0; } // m^2/s
    double lattice_viscosity() const { return kinematic_viscosity() * dt / (dx * dx); }
    double tau() const { return 3.0 * lattice_viscosity() + 0.5; }
    double velocity_scale() const { return dx / dt; }                          // m/s per lattice
    double acceleration_scale() const { return dx / (dt * dt); }               // m/s^2 per lattice
    double force_scale() const { return rho0 * dx * dx * dx * thickness / (dt * dt); } // N
    double sound_speed_squared() const { return dx * dx / (3.0 * dt * dt); }   // c_s^2, m^2/s^2
    double pressure_scale() const { return rho0 * sound_speed_squared(); }     // Pa per d(rho_lu)
    double node_mass() const { return rho0 * dx * dx * thickness; }            // kg at rho_lu = 1

    // Lattice Mach number of a speed in m/s: u dt / dx / c_s.
    double lattice_mach(double speed_m_s) const;
    // Empty when `speed_m_s` is below lattice Mach 0.1; otherwise a warning with the numbers.
    std::string mach_warning(double speed_m_s, const std::string& what) const;
    std::string describe() const; // one line: dx, dt, rho0, mu, nu, tau
};

} // namespace mush::lbm

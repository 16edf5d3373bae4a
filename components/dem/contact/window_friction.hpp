#pragma once
// Grain-window friction: the thin-sample cell holds each grain between two windows (Al2O3, the
// sample is about one grain thick), and a grain sliding along them shears the liquid film
// between its faces and the windows. For a film of thickness h_f of a liquid of viscosity mu on
// each of the two faces, the resisting force on a grain of in-plane area A moving at v is the
// Couette shear stress mu v / h_f over both faces:
//     F = -c A v,   c = 2 mu / h_f   (Pa s / m; `dem.window_friction`, 0 = off)
// and the torque on a grain turning at omega, integrated over the same faces:
//     T = -c J omega,  J = polar moment of the grain's area about its centroid (m^4).
// The law is linear (viscous): a lubricated contact, not dry Coulomb friction, which would need
// the normal load of the grain on the windows that a 2D model does not have. The force is a real
// force on the grain (its area, not the DEM's mass thickness), so it does not scale with the
// mass scaling of dem.thickness.
#include "body/vec2.hpp"

namespace mush::dem {

struct WindowFrictionForce {
    Vec2 force;    // N
    double torque; // N m
};

inline WindowFrictionForce window_friction(double coefficient_pa_s_per_m, double area_m2,
                                           double polar_moment_m4, Vec2 velocity,
                                           double angular_velocity) {
    return {-coefficient_pa_s_per_m * area_m2 * velocity,
            -coefficient_pa_s_per_m * polar_moment_m4 * angular_velocity};
}

} // namespace mush::dem

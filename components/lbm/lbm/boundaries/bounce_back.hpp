#pragma once
// Half-way bounce-back walls as a list of links. A link joins a liquid node x to a wall node
// w = x - c_i (fixed wall, moving wall, solid zone or an edge ghost). Before each pull step the
// wall node's slot for direction i is filled with what bounces back, so the fused loop pulls it
// like any other population; nothing in the loop tests for walls. Each (w, i) pair has exactly one
// liquid node, so the slots never collide.
//
// The momentum the wall takes in one step over this link is -(f_opp^* + f_i) c_i (Ladd's
// momentum exchange); it is summed per wall node into the solver's hydro_force.
#include "lbm/boundaries/moving_wall.hpp"
#include "lbm/lattice.hpp"

#include <cstdint>
#include <vector>

namespace mush::lbm {

struct WallLink {
    uint32_t fluid;       // padded index of the liquid node
    uint32_t wall;        // padded index of the wall node (may be a ghost)
    int32_t force_node;   // row-major interior index that receives the force, -1 for none
    uint8_t dir;          // i: the population pulled from the wall into the liquid node
    double velocity_coef; // 6 w_i (c_i . u_w) in lattice units (0 for a wall at rest)
    // Interpolated bounce-back for curved fixed walls (WallInterpolation): q is the fraction of
    // the link from the liquid node to the wall surface (1/2: plain half-way) and second the
    // padded index of the next liquid node away from the wall (x + c_i).
    double q = 0.5;
    uint32_t second = 0;
    // Row-major interior index whose solid velocity a moving wall's link takes (the force node,
    // or for an outlet ghost that continues a wall row, its edge node); -1: at rest.
    int32_t velocity_node = -1;
};

// Fills the bounce-back slots in L.f (the current populations) and accumulates the lattice
// momentum per step taken by each wall node into force_x/force_y (row-major interior arrays,
// entries for wall nodes are zeroed first). Serial: links are few next to nodes.
// `central_linear`: links with q != 1/2 use Ginzburg's central linear interpolation (CLI),
//   f_i(x) = f_opp^*(x) + k (f_opp^*(x + c_i) - f_i^*(x)),  k = (1 - 2q) / (1 + 2q),
// whose wall sits at q whatever the viscosity under TRT (Ginzburg, Verhaeghe & d'Humieres
// 2008); otherwise Bouzidi, Firdaouss & Lallemand's two-branch linear rule (2001), whose wall
// moves with tau: on a body-force Poiseuille channel with walls at q = 0.25 its profile error
// grows from 2.2% at tau 0.6 to 3.1% at tau 1.5, where CLI's stays at 2.04% (neither carries a
// body-force correction at the wall; tests/lbm/test_interpolated_walls.cpp).
inline void apply_wall_links(Lattice& L, const std::vector<WallLink>& links, double* force_x,
                             double* force_y, bool accumulate_force, bool central_linear) {
    if (accumulate_force)
        for (const WallLink& l : links)
            if (l.force_node >= 0)
                force_x[l.force_node] = force_y[l.force_node] = 0.0;
    for (const WallLink& l : links) {
        const int i = l.dir;
        // h = f - w and w_i = w_opp(i), so bounce-back reads the same on h as on f
        const double out = L.f[d2q9::opposite[i]][l.fluid];
        double back = out;
        // h = f - w is interpolated like f: the weights sum to one
        if (l.q != 0.5 && central_linear) {
            const double k = (1.0 - 2.0 * l.q) / (1.0 + 2.0 * l.q);
            back = out + k * (L.f[d2q9::opposite[i]][l.second] - L.f[i][l.fluid]);
        } else if (l.q != 0.5) {
            if (l.q < 0.5)
                back = 2.0 * l.q * out + (1.0 - 2.0 * l.q) * L.f[d2q9::opposite[i]][l.second];
            else
                back = out / (2.0 * l.q) + (2.0 * l.q - 1.0) / (2.0 * l.q) * L.f[i][l.fluid];
        }
        // The wall's density is rho0 (moving_wall.hpp): the terms of a sliding wall cancel
        // exactly, also at its ends.
        back += l.velocity_coef;
        L.f[i][l.wall] = back;
        if (accumulate_force && l.force_node >= 0) {
            // f_opp^* + f_i less 2 w_i: the momentum exchange relative to the reference state
            // rho0, so the force is that of the pressure change (the gauge pressure the solver
            // reports) and the shear. With the full populations a one-sided wall (the push
            // plate, a channel's lid) also carried rho0 c_s^2 x its length, a pressure that
            // exists only in lattice units and changes with dt (1.6e-6 N on a lid whose shear
            // was 1.8e-8 N). On a closed body the two agree.
            const double sum = out + back; // h = f - w
            force_x[l.force_node] -= sum * d2q9::cx[i];
            force_y[l.force_node] -= sum * d2q9::cy[i];
        }
    }
}

} // namespace mush::lbm

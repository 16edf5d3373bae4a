#pragma once
// Storage of the D2Q9 lattice: structure-of-arrays double populations (one contiguous array per
// direction, two copies for the pull scheme) on an nx x ny grid padded by one ghost layer on every
// side. The ghost layer carries periodic images, outlet states and the edge walls, so the
// stream-and-collide loop never tests for an edge.
//
// The arrays hold h_i = f_i - w_i, the populations minus their values at rest at rho = 1: the
// numbers stored are then of the size of the density and velocity changes, so round-off does not
// swamp small pressure changes (Eq. 10) and a closed box keeps its mass to ~1e-15 per step.
// Sums over h give rho - 1 and the momentum directly (sum_i w_i = 1, sum_i w_i c_i = 0).
#include "lbm/d2q9.hpp"

#include <array>
#include <cstddef>
#include <vector>

namespace mush::lbm {

// What lies beyond one edge of the domain.
enum class Edge {
    Wall,          // fixed half-way bounce-back (the ghost layer is a wall at rest)
    Periodic,      // the opposite edge (both edges of an axis must say so)
    Outflow,       // open outlet at rho0: equilibrium + extrapolated non-equilibrium (outflow.hpp)
    ZouHePressure, // prescribed pressure change (zou_he.hpp, zou_he_north_south.hpp)
    ZouHeVelocity, // prescribed uniform normal velocity (zou_he.hpp, zou_he_north_south.hpp)
};

struct Lattice {
    size_t nx = 0, ny = 0;
    size_t stride = 0; // padded row length, nx + 2
    size_t padded = 0; // (nx + 2) (ny + 2)
    std::array<std::vector<double>, d2q9::q> f;     // current h = f - w (post-collision)
    std::array<std::vector<double>, d2q9::q> f_new; // written by the next step

    Lattice() = default;
    Lattice(size_t nx_, size_t ny_)
        : nx(nx_), ny(ny_), stride(nx_ + 2), padded((nx_ + 2) * (ny_ + 2)) {
        for (int i = 0; i < d2q9::q; ++i) {
            f[i].assign(padded, 0.0);
            f_new[i].assign(padded, 0.0);
        }
    }
    // Padded index of interior node (x, y), x in [-1, nx], y in [-1, ny].
    size_t at(long x, long y) const {
        return static_cast<size_t>(y + 1) * stride + static_cast<size_t>(x + 1);
    }
    // Padded index -> row-major interior index y*nx + x (no check).
    size_t interior(size_t p) const { return (p / stride - 1) * nx + (p % stride - 1); }
    // Offset of the node that direction i pulls from: p - offset(i).
    long offset(int i) const { return d2q9::cx[i] + d2q9::cy[i] * static_cast<long>(stride); }
    void swap() { std::swap(f, f_new); }
};

} // namespace mush::lbm

#pragma once
// Periodic edges: before each step the ghost column/row receives a copy of the opposite interior
// column/row (all nine populations), so the pull loop streams across the edge without a test.
// x is copied first, then full padded rows in y, which also fills the corners.
#include "lbm/lattice.hpp"

#include <cstring>

namespace mush::lbm {

inline void copy_periodic_x(Lattice& L) {
    for (int i = 0; i < d2q9::q; ++i) {
        double* f = L.f[i].data();
        for (long y = 0; y < static_cast<long>(L.ny); ++y) {
            f[L.at(-1, y)] = f[L.at(static_cast<long>(L.nx) - 1, y)];
            f[L.at(static_cast<long>(L.nx), y)] = f[L.at(0, y)];
        }
    }
}

inline void copy_periodic_y(Lattice& L) {
    const long ny = static_cast<long>(L.ny);
    for (int i = 0; i < d2q9::q; ++i) {
        double* f = L.f[i].data();
        std::memcpy(f + L.at(-1, -1), f + L.at(-1, ny - 1), L.stride * sizeof(double));
        std::memcpy(f + L.at(-1, ny), f + L.at(-1, 0), L.stride * sizeof(double));
    }
}

} // namespace mush::lbm

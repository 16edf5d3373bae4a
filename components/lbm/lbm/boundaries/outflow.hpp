#pragma once
// Zero-gradient outflow on an edge: the ghost column/row copies the populations of the last
// interior one, so the populations entering the domain there are those that leave it one node
// further in (a first-order "do nothing" outlet, adequate well downstream of an obstacle).
#include "lbm/lattice.hpp"

#include <algorithm>

namespace mush::lbm {

enum class Side { West, East, South, North };

inline void copy_outflow(Lattice& L, Side side) {
    const long nx = static_cast<long>(L.nx), ny = static_cast<long>(L.ny);
    for (int i = 0; i < d2q9::q; ++i) {
        double* f = L.f[i].data();
        switch (side) {
        case Side::West:
            for (long y = -1; y <= ny; ++y)
                f[L.at(-1, y)] = f[L.at(0, std::clamp(y, 0L, ny - 1))];
            break;
        case Side::East:
            for (long y = -1; y <= ny; ++y)
                f[L.at(nx, y)] = f[L.at(nx - 1, std::clamp(y, 0L, ny - 1))];
            break;
        case Side::South:
            for (long x = -1; x <= nx; ++x)
                f[L.at(x, -1)] = f[L.at(std::clamp(x, 0L, nx - 1), 0)];
            break;
        case Side::North:
            for (long x = -1; x <= nx; ++x)
                f[L.at(x, ny)] = f[L.at(std::clamp(x, 0L, nx - 1), ny - 1)];
            break;
        }
    }
}

} // namespace mush::lbm

#pragma once
// Zou & He (1997) pressure and velocity edges on the south or north side: the constant-pressure
// (drained) boundary of a consolidation column, or the inlet/outlet of a flow through a pack
// along y. As zou_he.hpp does for west/east: after the wall links are filled, the three
// populations an edge node pulls from outside the domain are rebuilt from those it pulls from
// inside so that the node sees the prescribed density (pressure edge) or the prescribed normal
// velocity (velocity edge), with zero tangential velocity, and written into the ghost slots it
// pulls from (each slot is pulled by exactly one edge node). Standard equilibrium.
#include "lbm/lattice.hpp"

namespace mush::lbm {

// side_north = false: south edge (y = 0), true: north edge (y = ny - 1). `is_pressure`: value is
// the lattice density rho/rho0 to hold; else the lattice normal velocity uy (along +y).
// liquid(x) says which edge nodes are liquid (others are skipped).
template <class IsLiquid>
void apply_zou_he_y(Lattice& L, bool side_north, bool is_pressure, double value, IsLiquid liquid) {
    using d2q9::w;
    const long S = static_cast<long>(L.stride);
    const long ny = static_cast<long>(L.ny);
    for (long x = 0; x < static_cast<long>(L.nx); ++x) {
        if (!liquid(x))
            continue;
        const long p = static_cast<long>(L.at(x, side_north ? ny - 1 : 0));
        // f_i at p streams in from p - c_i.
        auto pull = [&](int i, long from) { return L.f[i][static_cast<size_t>(from)] + w[i]; };
        const double f0 = pull(0, p), f1 = pull(1, p - 1), f3 = pull(3, p + 1);
        if (!side_north) {
            // unknown: 2 (0,+1), 5 (+1,+1), 6 (-1,+1)
            const double f4 = pull(4, p + S), f7 = pull(7, p + 1 + S), f8 = pull(8, p - 1 + S);
            const double known = f0 + f1 + f3 + 2.0 * (f4 + f7 + f8);
            double rho, uy;
            if (is_pressure) {
                rho = value;
                uy = 1.0 - known / rho;
            } else {
                uy = value;
                rho = known / (1.0 - uy);
            }
            const double f2 = f4 + 2.0 / 3.0 * rho * uy;
            const double f5 = f7 - 0.5 * (f1 - f3) + rho * uy / 6.0;
            const double f6 = f8 + 0.5 * (f1 - f3) + rho * uy / 6.0;
            L.f[2][static_cast<size_t>(p - S)] = f2 - w[2];
            L.f[5][static_cast<size_t>(p - 1 - S)] = f5 - w[5];
            L.f[6][static_cast<size_t>(p + 1 - S)] = f6 - w[6];
        } else {
            // unknown: 4 (0,-1), 7 (-1,-1), 8 (+1,-1)
            const double f2 = pull(2, p - S), f5 = pull(5, p - 1 - S), f6 = pull(6, p + 1 - S);
            const double known = f0 + f1 + f3 + 2.0 * (f2 + f5 + f6);
            double rho, uy;
            if (is_pressure) {
                rho = value;
                uy = known / rho - 1.0;
            } else {
                uy = value;
                rho = known / (1.0 + uy);
            }
            const double f4 = f2 - 2.0 / 3.0 * rho * uy;
            const double f7 = f5 + 0.5 * (f1 - f3) - rho * uy / 6.0;
            const double f8 = f6 - 0.5 * (f1 - f3) - rho * uy / 6.0;
            L.f[4][static_cast<size_t>(p + S)] = f4 - w[4];
            L.f[7][static_cast<size_t>(p + 1 + S)] = f7 - w[7];
            L.f[8][static_cast<size_t>(p - 1 + S)] = f8 - w[8];
        }
    }
}

} // namespace mush::lbm

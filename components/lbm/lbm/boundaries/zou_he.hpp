#pragma once
// Zou & He (1997) pressure and velocity edges on the west or east side. After the wall links are
// filled, the populations an edge node will pull from outside the domain (the three pointing
// inwards) are reconstructed from those it pulls from inside, so that the node sees the prescribed
// density (pressure edge, zero tangential velocity) or the prescribed normal velocity (velocity
// edge); the result is written into the ghost slots the node pulls from. Standard (compressible)
// equilibrium; the edge nodes are ordinary liquid nodes that then collide as usual.
#include "lbm/lattice.hpp"

namespace mush::lbm {

// side_east = false: west edge (x = 0), true: east edge (x = nx - 1). `is_pressure`: value is the
// lattice density (rho/rho0); else the lattice normal velocity ux. liquid(y) says which edge nodes
// are liquid (others are skipped).
template <class IsLiquid>
void apply_zou_he(Lattice& L, bool side_east, bool is_pressure, double value, IsLiquid liquid) {
    using d2q9::w;
    const long S = static_cast<long>(L.stride);
    const long nx = static_cast<long>(L.nx);
    for (long y = 0; y < static_cast<long>(L.ny); ++y) {
        if (!liquid(y))
            continue;
        const long p = static_cast<long>(L.at(side_east ? nx - 1 : 0, y));
        auto pull = [&](int i, long from) { return L.f[i][static_cast<size_t>(from)] + w[i]; };
        const double f0 = pull(0, p), f2 = pull(2, p - S), f4 = pull(4, p + S);
        if (!side_east) {
            const double f3 = pull(3, p + 1), f6 = pull(6, p + 1 - S), f7 = pull(7, p + 1 + S);
            const double known = f0 + f2 + f4 + 2.0 * (f3 + f6 + f7);
            double rho, ux;
            if (is_pressure) {
                rho = value;
                ux = 1.0 - known / rho;
            } else {
                ux = value;
                rho = known / (1.0 - ux);
            }
            const double f1 = f3 + 2.0 / 3.0 * rho * ux;
            const double f5 = f7 - 0.5 * (f2 - f4) + rho * ux / 6.0;
            const double f8 = f6 + 0.5 * (f2 - f4) + rho * ux / 6.0;
            L.f[1][static_cast<size_t>(p - 1)] = f1 - w[1];
            L.f[5][static_cast<size_t>(p - 1 - S)] = f5 - w[5];
            L.f[8][static_cast<size_t>(p - 1 + S)] = f8 - w[8];
        } else {
            const double f1 = pull(1, p - 1), f5 = pull(5, p - 1 - S), f8 = pull(8, p - 1 + S);
            const double known = f0 + f2 + f4 + 2.0 * (f1 + f5 + f8);
            double rho, ux;
            if (is_pressure) {
                rho = value;
                ux = known / rho - 1.0;
            } else {
                ux = value;
                rho = known / (1.0 + ux);
            }
            const double f3 = f1 - 2.0 / 3.0 * rho * ux;
            const double f7 = f5 + 0.5 * (f2 - f4) - rho * ux / 6.0;
            const double f6 = f8 - 0.5 * (f2 - f4) - rho * ux / 6.0;
            L.f[3][static_cast<size_t>(p + 1)] = f3 - w[3];
            L.f[7][static_cast<size_t>(p + 1 + S)] = f7 - w[7];
            L.f[6][static_cast<size_t>(p + 1 - S)] = f6 - w[6];
        }
    }
}

} // namespace mush::lbm

#pragma once
// Open (outlet) edge held at the reference density rho0: before each step the ghost column/row
// receives, per node, the equilibrium at rho0 and the velocity of the adjacent interior node plus
// that node's non-equilibrium part (non-equilibrium extrapolation, Guo, Zheng & Shi 2002). The
// density anchor lets an inflow leave without the pressure level drifting; the copied
// non-equilibrium keeps the outlet second-order for the stresses.
#include "lbm/lattice.hpp"

#include <algorithm>

namespace mush::lbm {

enum class Side { West, East, South, North };

inline void fill_outlet_node(Lattice& L, size_t ghost, size_t inner, bool incompressible) {
    using namespace d2q9;
    double h[q], heq[q], heq0[q];
    double drho = 0, jx = 0, jy = 0;
    for (int i = 0; i < q; ++i) {
        h[i] = L.f[i][inner];
        drho += h[i];
        jx += h[i] * cx[i];
        jy += h[i] * cy[i];
    }
    const double rho_u = incompressible ? 1.0 : 1.0 + drho;
    const double ux = jx / rho_u, uy = jy / rho_u;
    equilibrium_deviation(drho, rho_u, ux, uy, heq);
    equilibrium_deviation(0.0, 1.0, ux, uy, heq0);
    for (int i = 0; i < q; ++i)
        L.f[i][ghost] = heq0[i] + (h[i] - heq[i]);
}

// `periodic_along`: the edge's own direction (y for West/East, x for South/North) is periodic,
// so a corner ghost is the outlet value of the periodic image, not of the nearest corner node
// (node (0, ny - 1) of a north outlet pulls f8 from the corner ghost (-1, ny), whose image is
// (nx - 1, ny)).
inline void fill_outlet(Lattice& L, Side side, bool incompressible, bool periodic_along = false) {
    const long nx = static_cast<long>(L.nx), ny = static_cast<long>(L.ny);
    const auto along = [&](long c, long n) {
        return periodic_along ? (c + n) % n : std::clamp(c, 0L, n - 1);
    };
    switch (side) {
    case Side::West:
        for (long y = -1; y <= ny; ++y)
            fill_outlet_node(L, L.at(-1, y), L.at(0, along(y, ny)), incompressible);
        break;
    case Side::East:
        for (long y = -1; y <= ny; ++y)
            fill_outlet_node(L, L.at(nx, y), L.at(nx - 1, along(y, ny)), incompressible);
        break;
    case Side::South:
        for (long x = -1; x <= nx; ++x)
            fill_outlet_node(L, L.at(x, -1), L.at(along(x, nx), 0), incompressible);
        break;
    case Side::North:
        for (long x = -1; x <= nx; ++x)
            fill_outlet_node(L, L.at(x, ny), L.at(along(x, nx), ny - 1), incompressible);
        break;
    }
}

} // namespace mush::lbm

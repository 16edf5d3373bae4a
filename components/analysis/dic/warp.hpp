#pragma once
// First-order (affine) subset shape function of subset-based DIC: a reference point at offset
// (dx, dy) from the subset centre maps to (dx + u + ux dx + uy dy, dy + v + vx dx + vy dy).
#include <cmath>

namespace mush::analysis {

struct Warp {
    double u = 0, ux = 0, uy = 0, v = 0, vx = 0, vy = 0; // px, 1, 1, px, 1, 1

    // The same affine map expressed about a centre shifted by (ddx, ddy) (neighbour seeding).
    Warp shifted(double ddx, double ddy) const {
        Warp w = *this;
        w.u += ux * ddx + uy * ddy;
        w.v += vx * ddx + vy * ddy;
        return w;
    }
    // W(this) composed with the inverse of W(d): the inverse-compositional update.
    Warp compose_inverse(const Warp& d) const {
        // Homogeneous 3x3 matrices [[1+ux, uy, u], [vx, 1+vy, v], [0, 0, 1]].
        const double a = 1 + d.ux, b = d.uy, c = d.vx, e = 1 + d.vy;
        const double det = a * e - b * c;
        const double ia = e / det, ib = -b / det, ic = -c / det, ie = a / det;
        const double iu = -(ia * d.u + ib * d.v), iv = -(ic * d.u + ie * d.v);
        const double A = 1 + ux, B = uy, C = vx, E = 1 + vy;
        Warp r;
        r.ux = A * ia + B * ic - 1;
        r.uy = A * ib + B * ie;
        r.u = A * iu + B * iv + u;
        r.vx = C * ia + E * ic;
        r.vy = C * ib + E * ie - 1;
        r.v = C * iu + E * iv + v;
        return r;
    }
};

} // namespace mush::analysis

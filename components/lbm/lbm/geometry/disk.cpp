#include "lbm/geometry/disk.hpp"

#include <algorithm>
#include <cmath>

namespace mush::lbm {

void add_disk(const Disk& d, size_t nx, size_t ny, double dx, bool px, bool py,
              std::vector<double>& eps, std::vector<double>& us, int s) {
    const double r = d.radius / dx, cx = d.x / dx, cy = d.y / dx; // lattice units
    const long x0 = static_cast<long>(std::floor(cx - r)) - 1;
    const long x1 = static_cast<long>(std::ceil(cx + r)) + 1;
    const long y0 = static_cast<long>(std::floor(cy - r)) - 1;
    const long y1 = static_cast<long>(std::ceil(cy + r)) + 1;
    const long NX = static_cast<long>(nx), NY = static_cast<long>(ny);
    const double r2 = r * r, h = 1.0 / s;
    for (long y = y0; y <= y1; ++y)
        for (long x = x0; x <= x1; ++x) {
            long ix = x, iy = y;
            if (px)
                ix = ((x % NX) + NX) % NX;
            if (py)
                iy = ((y % NY) + NY) % NY;
            if (ix < 0 || iy < 0 || ix >= NX || iy >= NY)
                continue;
            // Quick reject/accept by the distance of the cell's corners.
            const double dxn = std::max({static_cast<double>(x) - cx, 0.0, cx - (x + 1.0)});
            const double dyn = std::max({static_cast<double>(y) - cy, 0.0, cy - (y + 1.0)});
            if (dxn * dxn + dyn * dyn >= r2)
                continue;
            int covered = 0;
            for (int j = 0; j < s; ++j)
                for (int i = 0; i < s; ++i) {
                    const double sx = x + (i + 0.5) * h - cx, sy = y + (j + 0.5) * h - cy;
                    covered += (sx * sx + sy * sy < r2);
                }
            if (covered == 0)
                continue;
            const size_t m = static_cast<size_t>(iy * NX + ix);
            eps[m] = std::min(1.0, eps[m] + static_cast<double>(covered) / (s * s));
            const double rx = (x + 0.5 - cx) * dx, ry = (y + 0.5 - cy) * dx;
            us[2 * m] = d.vx - d.omega * ry;
            us[2 * m + 1] = d.vy + d.omega * rx;
        }
}

std::vector<size_t> nodes_inside(const Disk& d, size_t nx, size_t ny, double dx) {
    std::vector<size_t> out;
    const double r = d.radius / dx, cx = d.x / dx, cy = d.y / dx;
    for (size_t y = 0; y < ny; ++y)
        for (size_t x = 0; x < nx; ++x) {
            const double ex = x + 0.5 - cx, ey = y + 0.5 - cy;
            if (ex * ex + ey * ey <= r * r)
                out.push_back(y * nx + x);
        }
    return out;
}

} // namespace mush::lbm

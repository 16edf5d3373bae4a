#include "pack_figures.hpp"

#include "contact/neighbour_search.hpp"

#include <algorithm>
#include <cmath>

namespace mush::bench {

PackFigures pack_figures(const DiskState& s, const std::vector<double>& radius,
                         const std::vector<double>& mass, const BoxWalls& w, double kn) {
    PackFigures f;
    const size_t n = radius.size();
    mush::dem::Circles c;
    c.position = s.position;
    c.radius = radius;
    c.body.resize(n);
    c.offset.assign(n, {0, 0});
    for (size_t k = 0; k < n; ++k) {
        c.body[k] = int32_t(k);
        f.kinetic_energy +=
            0.5 * mass[k] * s.velocity[k].squaredNorm() +
            0.25 * mass[k] * radius[k] * radius[k] * s.angular_velocity[k] * s.angular_velocity[k];
        const auto& x = s.position[k];
        const double r = radius[k];
        f.wall_contacts += (x.x() - w.left < r) + (w.right - x.x() < r) + (x.y() - w.bottom < r) +
                           (w.top - x.y() < r);
    }
    double overlap_sum = 0;
    for (const auto& p : mush::dem::find_circle_pairs(c, 0.0)) {
        const double overlap = radius[size_t(p.i)] + radius[size_t(p.j)] -
                               (s.position[size_t(p.i)] - s.position[size_t(p.j)]).norm();
        if (overlap > 0) {
            ++f.disk_contacts;
            overlap_sum += overlap;
        }
    }
    if (f.disk_contacts > 0)
        f.mean_overlap = overlap_sum / double(f.disk_contacts);
    f.mean_normal_force = kn * f.mean_overlap;
    f.coordination = n ? 2.0 * double(f.disk_contacts) / double(n) : 0;
    return f;
}

double max_position_difference(const DiskState& a, const DiskState& b) {
    double d = 0;
    for (size_t k = 0; k < std::min(a.position.size(), b.position.size()); ++k)
        d = std::max(d, (a.position[k] - b.position[k]).norm());
    return d;
}

} // namespace mush::bench

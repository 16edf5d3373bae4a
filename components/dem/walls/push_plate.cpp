#include "walls/push_plate.hpp"

#include "common/error.hpp"

#include <algorithm>

namespace mush::dem {

int32_t add_push_plate(Simulation& sim, double x0f, double x1f, double speed) {
    const Circles& C = sim.circles();
    if (C.size() == 0)
        throw InputError("push plate: no grains");
    if (!(0 <= x0f && x0f < x1f && x1f <= 1))
        throw InputError("push plate: need 0 <= x_min < x_max <= 1 (fractions of the width)");
    double xmin = 1e300, xmax = -1e300, ymin = 1e300;
    for (size_t c = 0; c < C.size(); ++c) {
        xmin = std::min(xmin, C.position[c].x() - C.radius[c]);
        xmax = std::max(xmax, C.position[c].x() + C.radius[c]);
        ymin = std::min(ymin, C.position[c].y() - C.radius[c]);
    }
    Wall w;
    w.name = "push_plate";
    w.a = {xmin + x0f * (xmax - xmin), ymin};
    w.b = {xmin + x1f * (xmax - xmin), ymin};
    w.inward_normal = {0, 1};
    w.velocity = {0, speed};
    w.mode = WallMode::Prescribed;
    return sim.add_wall(w);
}

double plate_stress(const Simulation& sim, int32_t wall) {
    const Wall& w = sim.walls()[size_t(wall)];
    return -w.contact_force.dot(w.inward_normal) / w.length();
}

} // namespace mush::dem

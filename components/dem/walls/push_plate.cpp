#include "walls/push_plate.hpp"

#include "common/error.hpp"

#include <algorithm>
#include <cmath>
#include <string>

namespace mush::dem {

int32_t add_push_plate(Simulation& sim, double x0f, double x1f, double speed, double tilt) {
    const Circles& C = sim.circles();
    if (C.size() == 0)
        throw InputError("push plate: no grains");
    if (!(0 <= x0f && x0f < x1f && x1f <= 1))
        throw InputError("push plate: need 0 <= x_min < x_max <= 1 (fractions of the width)");
    if (!(std::abs(tilt) < 0.4))
        throw InputError("shear.plate_tilt: " + std::to_string(tilt) +
                         " rad; expected |tilt| < 0.4 rad (the analysis finds the plate as "
                         "the prescribed wall whose normal is within 25 degrees of +y)");
    double xmin = 1e300, xmax = -1e300, ymin = 1e300;
    for (size_t c = 0; c < C.size(); ++c) {
        xmin = std::min(xmin, C.position[c].x() - C.radius[c]);
        xmax = std::max(xmax, C.position[c].x() + C.radius[c]);
        ymin = std::min(ymin, C.position[c].y() - C.radius[c]);
    }
    Wall w;
    w.name = "push_plate";
    const double xa = xmin + x0f * (xmax - xmin), xb = xmin + x1f * (xmax - xmin);
    const double rise = (xb - xa) * std::tan(tilt); // b.y - a.y
    w.a = {xa, ymin - std::max(0.0, rise)};
    w.b = {xb, ymin + std::min(0.0, rise)};
    w.inward_normal = {-std::sin(tilt), std::cos(tilt)};
    w.velocity = {0, speed};
    w.mode = WallMode::Prescribed;
    return sim.add_wall(w);
}

double plate_stress(const Simulation& sim, int32_t wall) {
    const Wall& w = sim.walls()[size_t(wall)];
    return -w.contact_force.dot(w.inward_normal) / w.length();
}

} // namespace mush::dem

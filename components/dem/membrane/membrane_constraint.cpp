#include "membrane/membrane_constraint.hpp"

namespace mush::dem {

Vec2 apply_membrane_constraint(const std::vector<int32_t>& chain, const Bodies& bodies,
                               double force, std::vector<Vec2>& body_force,
                               Vec2 reference_velocity) {
    const size_t n = chain.size();
    Vec2 total{0, 0};
    if (n < 3 || force <= 0)
        return total;
    for (size_t k = 0; k < n; ++k) {
        const auto b = size_t(chain[k]);
        const Vec2& prev = bodies.position[size_t(chain[(k + n - 1) % n])];
        const Vec2& next = bodies.position[size_t(chain[(k + 1) % n])];
        const Vec2 tangent = next - prev;
        const double len = tangent.norm();
        if (len <= 0)
            continue;
        const Vec2 outward{tangent.y() / len, -tangent.x() / len};
        if ((bodies.velocity[b] - reference_velocity).dot(outward) > 0) {
            body_force[b] -= force * outward;
            total -= force * outward;
        }
    }
    return total;
}

} // namespace mush::dem

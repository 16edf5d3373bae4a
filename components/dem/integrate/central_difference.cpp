#include "integrate/central_difference.hpp"

#include "common/index_loops.hpp"

#include <cmath>

namespace mush::dem {

namespace {
constexpr int64_t kParallelMin = 4096; // see simulation.cpp
}

double central_difference_step(Bodies& B, const std::vector<Vec2>& force,
                               const std::vector<double>& torque, double dt, double alpha) {
    const auto nb = int64_t(B.size());
    return sum_over(nb, nb >= kParallelMin, [&](int64_t bi) {
        const auto b = size_t(bi);
        Vec2 f = force[b];
        double tq = torque[b];
        Vec2& v = B.velocity[b];
        double& w = B.angular_velocity[b];
        if (alpha > 0) {
            for (int a = 0; a < 2; ++a)
                if (v[a] != 0)
                    f[a] -= alpha * std::fabs(f[a]) * (v[a] > 0 ? 1 : -1);
            if (w != 0)
                tq -= alpha * std::fabs(tq) * (w > 0 ? 1 : -1);
        }
        const Vec2 v_old = v;
        const double w_old = w;
        v += f * (dt / B.mass[b]);
        w += tq * (dt / B.inertia[b]);
        B.position[b] += v * dt;
        B.angle[b] += w * dt;
        const Vec2 v_mid = 0.5 * (v_old + v);
        const double w_mid = 0.5 * (w_old + w);
        return 0.5 * B.mass[b] * v_mid.squaredNorm() + 0.5 * B.inertia[b] * w_mid * w_mid;
    });
}

} // namespace mush::dem

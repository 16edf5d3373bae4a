#include "disk_pack.hpp"

#include "common/error.hpp"
#include "common/run_directory.hpp"
#include "walls/servo.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>

namespace mush::bench {

using mush::dem::Parameters;
using mush::dem::Simulation;
using mush::dem::Vec2;
using mush::dem::Wall;
using mush::dem::WallMode;

Simulation make_disk_pack(const DiskPackSpec& s, DiskPackReport& rep) {
    if (s.radii.size() < 4)
        throw InputError("disk pack: need at least 4 disks");
    std::mt19937_64 rng(s.seed);
    std::vector<double> radii = s.radii;
    std::shuffle(radii.begin(), radii.end(), rng);
    const double r_max = *std::max_element(radii.begin(), radii.end());
    // Square lattice, spacing just over the largest diameter: no overlap at the start.
    const auto side = size_t(std::ceil(std::sqrt(double(radii.size()))));
    const double a = 2.02 * r_max, L = double(side) * a;

    // Compression: every stiffness in the timed law's proportions (wall / grain), so that the
    // balanced pack stays balanced when the timed law replaces this one.
    const auto& timed = s.timed.contact;
    Parameters gen;
    gen.thickness = s.thickness;
    gen.contact.plastic = false;
    gen.contact.kn_elastic = gen.contact.kn_membrane = s.kn_generation;
    gen.contact.kn_wall = s.kn_generation * timed.kn_wall / timed.kn_elastic;
    gen.contact.kappa = timed.kappa;
    gen.contact.friction = s.friction_generation;
    gen.contact.wall_friction = 0;
    gen.contact.rolling = gen.contact.wall_rolling = 0;
    gen.local_damping = 0.7;
    gen.dt_safety = 0.2;
    Simulation sim(gen);
    for (size_t k = 0; k < radii.size(); ++k) {
        const Vec2 c{(double(k % side) + 0.5) * a, (double(k / side) + 0.5) * a};
        sim.add_body({{c, radii[k]}}, s.density);
    }
    // Walls 0 bottom, 1 right, 2 top, 3 left, long enough to cover the corners; the stress of
    // each is measured over the spacing of the two walls across it.
    const Vec2 in[4] = {{0, 1}, {-1, 0}, {0, -1}, {1, 0}};
    const double e = 0.5 * L;
    const Vec2 wa[4] = {{-e, 0}, {L, -e}, {L + e, L}, {0, L + e}};
    const Vec2 wb[4] = {{L + e, 0}, {L, L + e}, {-e, L}, {0, -e}};
    const char* names[4] = {"bottom", "right", "top", "left"};
    for (int k = 0; k < 4; ++k) {
        Wall w;
        w.name = names[k];
        w.a = wa[k];
        w.b = wb[k];
        w.mode = WallMode::Servo;
        w.inward_normal = in[k];
        w.target_stress = s.target_stress;
        w.servo_max_speed = s.servo_max_speed;
        w.span_wall_a = (k % 2 == 0) ? 3 : 0;
        w.span_wall_b = (k % 2 == 0) ? 1 : 2;
        sim.add_wall(w);
    }
    const double t0 = mush::wall_seconds();
    const int chunk = 200;
    while (rep.steps < s.max_steps) {
        sim.advance(chunk);
        rep.steps += chunk;
        double smin = 1e300, smax = -1e300, wall_speed = 0;
        for (const auto& w : sim.walls()) {
            const double st = mush::dem::measured_stress(w, sim.walls());
            smin = std::min(smin, st);
            smax = std::max(smax, st);
            wall_speed = std::max(wall_speed, w.velocity.norm());
        }
        rep.wall_stress_min = smin;
        rep.wall_stress_max = smax;
        if (smin > 0.98 * s.target_stress && smax < 1.02 * s.target_stress &&
            std::max(sim.max_speed(), wall_speed) < s.settle_speed) {
            rep.settled = true;
            break;
        }
    }
    rep.seconds = mush::wall_seconds() - t0;
    for (auto& w : sim.walls()) {
        w.mode = WallMode::Prescribed;
        w.velocity = {0, 0};
    }
    rep.box_width = sim.walls()[1].a.x() - sim.walls()[3].a.x();
    rep.box_height = sim.walls()[2].a.y() - sim.walls()[0].a.y();
    double area = 0;
    for (double r : radii)
        area += std::numbers::pi * r * r;
    rep.packing = area / (rep.box_width * rep.box_height);

    sim.set_parameters(s.timed);
    sim.restore(0.0, 0, {}, {}); // the compression's shear springs (at 1e4 N/m) are dropped
    std::uniform_real_distribution<double> U(-s.shake_speed, s.shake_speed);
    auto& B = sim.mutable_bodies();
    for (auto& v : B.velocity)
        v = {U(rng), U(rng)};
    for (auto& w : B.angular_velocity)
        w = 0;
    sim.invalidate_neighbours();
    return sim;
}

} // namespace mush::bench

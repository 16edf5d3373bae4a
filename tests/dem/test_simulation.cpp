// Whole-simulation behaviour: neighbour search against brute force, momentum conservation,
// identical results for 1 and 2 threads, servo walls reaching their target stress.
#include "contact/neighbour_search.hpp"
#include "simulation.hpp"
#include "walls/push_plate.hpp"
#include "walls/servo.hpp"

#include <algorithm>
#include <cmath>
#include <catch2/catch.hpp>
#include <omp.h>
#include <random>

using namespace mush::dem;

namespace {
Simulation random_pack(int n, unsigned seed, double friction = 0.05) {
    Parameters p;
    p.contact.kn_elastic = 4e-3;
    p.contact.friction = friction;
    p.contact.yield_overlap = 2e-6;
    Simulation sim(p);
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> U(0, 1);
    const int side = int(std::sqrt(double(n))) + 1;
    for (int k = 0; k < n; ++k) {
        const Vec2 c{(k % side) * 110e-6 + 5e-6 * U(rng), (k / side) * 110e-6 + 5e-6 * U(rng)};
        const double r = 40e-6 + 10e-6 * U(rng);
        const double a = 6.283 * U(rng);
        const Vec2 d = 0.5 * r * Vec2(std::cos(a), std::sin(a));
        sim.add_body({{c - d, r}, {c + d, r}}, 2620);
        sim.mutable_bodies().velocity.back() = {1e-5 * (U(rng) - 0.5), 1e-5 * (U(rng) - 0.5)};
    }
    return sim;
}
// Four separated disks on a 1 mm square, listed clockwise (stored counter-clockwise), as a
// membrane.
Simulation square_membrane(const Parameters& p) {
    Simulation sim(p);
    const double r = 50e-6, s = 1e-3;
    const Vec2 c[4] = {{0, 0}, {0, s}, {s, s}, {s, 0}};
    for (const auto& x : c)
        sim.add_body({{x, r}}, 2620);
    sim.set_membrane({0, 1, 2, 3});
    return sim;
}
} // namespace

TEST_CASE("cell-list pairs equal brute force") {
    Simulation sim = random_pack(300, 3);
    sim.advance(1);
    const Circles& c = sim.circles();
    const double skin = 5e-6;
    const auto pairs = find_circle_pairs(c, skin);
    size_t brute = 0;
    for (size_t i = 0; i < c.size(); ++i)
        for (size_t j = i + 1; j < c.size(); ++j)
            if (c.body[i] != c.body[j] &&
                (c.position[i] - c.position[j]).norm() < c.radius[i] + c.radius[j] + skin)
                ++brute;
    CHECK(pairs.size() == brute);
}

TEST_CASE("free pack conserves linear momentum") {
    Simulation sim = random_pack(400, 5);
    Vec2 p0{0, 0};
    for (size_t b = 0; b < sim.bodies().size(); ++b)
        p0 += sim.bodies().mass[b] * sim.bodies().velocity[b];
    sim.advance(2000);
    Vec2 p1{0, 0};
    double scale = 0;
    for (size_t b = 0; b < sim.bodies().size(); ++b) {
        p1 += sim.bodies().mass[b] * sim.bodies().velocity[b];
        scale += sim.bodies().mass[b] * sim.bodies().velocity[b].norm();
    }
    CHECK((p1 - p0).norm() / scale < 1e-12);
    CHECK(sim.contacts().size() > 100);
}

TEST_CASE("results are bit-identical for 1 and 2 threads") {
    auto run = [](int threads) {
        omp_set_num_threads(threads);
        Simulation sim = random_pack(500, 11);
        sim.advance(1500);
        return sim;
    };
    const Simulation a = run(1), b = run(2);
    omp_set_num_threads(2);
    bool same = true;
    for (size_t k = 0; k < a.bodies().size(); ++k)
        same = same && a.bodies().position[k] == b.bodies().position[k] &&
               a.bodies().angular_velocity[k] == b.bodies().angular_velocity[k];
    CHECK(same);
}

TEST_CASE("servo box compresses a loose pack to the target stress") {
    Parameters p;
    p.contact.plastic = false;
    p.contact.kn_elastic = 1e4;
    p.contact.kn_wall = 1e4;
    p.contact.friction = 0.3;
    p.contact.wall_friction = 0;
    p.contact.rolling = p.contact.wall_rolling = 0;
    p.local_damping = 0.7;
    Simulation sim(p);
    std::mt19937_64 rng(1);
    std::uniform_real_distribution<double> U(0, 1);
    const int side = 20;
    const double s = 200e-6, L = side * s;
    for (int k = 0; k < side * side; ++k)
        sim.add_body({{{(k % side + 0.5) * s, (k / side + 0.5) * s}, 50e-6 + 20e-6 * U(rng)}},
                     2620);
    const double target = 500; // N/m
    // Walls: 0 bottom, 1 right, 2 top, 3 left; extended past the corners.
    const Vec2 in[4] = {{0, 1}, {-1, 0}, {0, -1}, {1, 0}};
    const double e = 0.5 * L;
    const Vec2 a[4] = {{-e, 0}, {L, -e}, {L + e, L}, {0, L + e}};
    const Vec2 b[4] = {{L + e, 0}, {L, L + e}, {-e, L}, {0, -e}};
    for (int k = 0; k < 4; ++k) {
        Wall w;
        w.a = a[k];
        w.b = b[k];
        w.mode = WallMode::Servo;
        w.inward_normal = in[k];
        w.target_stress = target;
        w.servo_max_speed = 0.05;
        w.span_wall_a = (k % 2 == 0) ? 3 : 0;
        w.span_wall_b = (k % 2 == 0) ? 1 : 2;
        sim.add_wall(w);
    }
    sim.advance(40000);
    for (const auto& w : sim.walls())
        CHECK(measured_stress(w, sim.walls()) == Approx(target).epsilon(0.02));
}

TEST_CASE("membrane constraint pushes an outward-moving membrane grain inward with F_N") {
    Parameters p;
    p.membrane_force = 1e-8;
    Simulation sim = square_membrane(p);
    REQUIRE(sim.membrane_chain().front() == 3);
    // Body 0 at the bottom-left corner moves outward (down-left); its neighbours are 1 and 3, so
    // the outward normal is along (-1, -1)/sqrt(2).
    sim.mutable_bodies().velocity[0] = {-1e-6, -1e-6};
    const Vec2 v0 = sim.bodies().velocity[0];
    sim.step();
    const Vec2 dv = sim.bodies().velocity[0] - v0;
    const double expected = p.membrane_force * sim.dt() / sim.bodies().mass[0];
    CHECK(dv.x() == Approx(expected / std::sqrt(2.0)).epsilon(1e-9));
    CHECK(dv.y() == Approx(expected / std::sqrt(2.0)).epsilon(1e-9));
    // A grain moving inward feels nothing.
    CHECK(sim.bodies().velocity[2] == Vec2(0, 0));
    // The membrane's net reaction on the sample is that one grain's F_N, and its impulse
    // accumulates F_N dt per step (the shear stage's time series reports it, run_command.cpp).
    const double f = p.membrane_force / std::sqrt(2.0);
    CHECK(sim.membrane_reaction().x() == Approx(f).epsilon(1e-12));
    CHECK(sim.membrane_reaction().y() == Approx(f).epsilon(1e-12));
    CHECK(sim.membrane_impulse().y() == Approx(f * sim.dt()).epsilon(1e-12));
}

TEST_CASE("a membrane relative to the sample leaves a translation free and resists a bulge") {
    Parameters p;
    p.membrane_force = 1e-8;
    p.membrane_relative = true;
    Simulation sim = square_membrane(p);
    // All four move up together: the paper's constraint would push the top two down; this one
    // sees no grain move outward relative to the membrane.
    for (auto& v : sim.mutable_bodies().velocity)
        v = {0, 1e-6};
    sim.step();
    CHECK(sim.membrane_reaction().norm() == 0.0);
    for (const auto& v : sim.bodies().velocity)
        CHECK(v == Vec2(0, 1e-6));
    // On top of that motion two opposite corners bulge outward (the mean stays): they are
    // pushed back with F_N each, the other two feel nothing, and the net reaction is zero.
    sim.mutable_bodies().velocity[0] += Vec2(-1e-6, -1e-6);
    sim.mutable_bodies().velocity[2] += Vec2(1e-6, 1e-6);
    const Vec2 v0 = sim.bodies().velocity[0];
    sim.step();
    const double dv = p.membrane_force * sim.dt() / sim.bodies().mass[0] / std::sqrt(2.0);
    CHECK(sim.bodies().velocity[0].x() - v0.x() == Approx(dv).epsilon(1e-9));
    CHECK(sim.bodies().velocity[0].y() - v0.y() == Approx(dv).epsilon(1e-9));
    CHECK(sim.bodies().velocity[1] == Vec2(0, 1e-6));
    CHECK(sim.membrane_reaction().norm() < 1e-12 * p.membrane_force);
}

TEST_CASE("a grain pressed onto a membrane grain: linear at k_n,mem, or the grains' plastic law") {
    // The square membrane and a grain overlapping its corner at (1 mm, 1 mm) by 5 U_y.
    auto contact_force = [](bool grain_law) {
        Parameters p;
        p.contact.yield_overlap = 4e-7;
        p.membrane_grain_plastic = grain_law;
        p.dt = 1e-12; // one force evaluation, nothing moves measurably
        Simulation sim = square_membrane(p);
        const double r = 50e-6, overlap = 2e-6;
        const double off = (2 * r - overlap) / std::sqrt(2.0);
        sim.add_body({{{1e-3 + off, 1e-3 + off}, r}}, 2620);
        sim.step();
        double f = 0;
        for (const auto& c : sim.contacts())
            if (c.circle_j >= 0)
                f = std::max(f, c.force_on_j.norm());
        return f;
    };
    const ContactParameters c;
    CHECK(contact_force(false) == Approx(c.kn_membrane * 2e-6).epsilon(1e-6));
    // Past yield on virgin loading: F_y + k_n,p (U - U_y), F_y = k_n,e U_y.
    CHECK(contact_force(true) ==
          Approx(c.kn_elastic * 4e-7 + c.kn_plastic * (2e-6 - 4e-7)).epsilon(1e-6));
}

namespace {
// Two touching disks of radius 50 um, bonded, separating at 2e-4 m/s.
void add_separating_bonded_pair(Simulation& sim) {
    const double r = 50e-6;
    sim.add_body({{{0, 0}, r}}, 2620);
    sim.add_body({{{2 * r, 0}, r}}, 2620);
    sim.add_bond(0, 1);
    sim.mutable_bodies().velocity[0] = {-1e-4, 0};
    sim.mutable_bodies().velocity[1] = {1e-4, 0};
}
} // namespace

TEST_CASE("a bonded pair resists separation and the bond breaks past its strength") {
    Parameters p;
    p.bond.normal_stiffness_per_area = 1e3;
    p.bond.tensile_strength = 1e-3; // Pa, weak on purpose
    p.dt = 1e-4;
    Simulation sim(p);
    add_separating_bonded_pair(sim);
    int broke = 0;
    sim.on_bond_break([&](const std::string&) { ++broke; });
    sim.advance(50);
    CHECK(sim.bodies().velocity[1].x() < 1e-4); // pulled back
    sim.advance(5000);
    CHECK(broke == 1);
    CHECK(sim.broken_bond_count() == 1);
}

TEST_CASE("a bond's stiffness does not scale with dem.thickness, as the contacts' does not") {
    // dem.thickness sets the grains' mass (rho A t); the contacts' N/m and the bonds' Table 3
    // values are PFC2D's, per 1 m of thickness, whatever t the mass is given.
    auto bond_force_after_one_step = [](double thickness) {
        Parameters p;
        p.thickness = thickness;
        p.bond.normal_stiffness_per_area = 1e3;
        p.dt = 1e-4;
        Simulation sim(p);
        add_separating_bonded_pair(sim);
        sim.advance(1);
        return sim.bonds()[0].normal_force;
    };
    const double unit = bond_force_after_one_step(1.0);
    // -k A v_n dt with A = 2 (0.5 r) x 1 m: the pair separates at 2e-4 m/s
    CHECK(unit == Approx(-1e3 * 2 * 25e-6 * 2e-4 * 1e-4).epsilon(1e-9));
    CHECK(bond_force_after_one_step(180e-6) == Approx(unit).epsilon(1e-12));
}

TEST_CASE("a tilted push plate starts clear of the pack, its higher end at the lowest grain") {
    Parameters p;
    p.contact.kn_elastic = 4e-3;
    for (double tilt : {0.1, -0.07, 0.0}) {
        Simulation sim(p);
        for (int k = 0; k < 10; ++k) // a row of single-circle grains, bottoms at y = -40 um
            sim.add_body({{Vec2{k * 100e-6, 0.0}, 40e-6}}, 2620);
        const int32_t w = add_push_plate(sim, 0.25, 0.75, 30e-6, tilt);
        const Wall& plate = sim.walls()[size_t(w)];
        CHECK(plate.inward_normal.x() == Approx(-std::sin(tilt)));
        CHECK(plate.inward_normal.y() == Approx(std::cos(tilt)));
        // the face is along the segment, the normal perpendicular to it
        CHECK((plate.b - plate.a).dot(plate.inward_normal) == Approx(0).margin(1e-15));
        CHECK(std::max(plate.a.y(), plate.b.y()) == Approx(-40e-6));
        CHECK(plate.b.y() - plate.a.y() == Approx(490e-6 * std::tan(tilt)).margin(1e-15));
        CHECK(plate.velocity.y() == 30e-6);
        CHECK(plate.velocity.x() == 0);
        // no grain inside: the gap from every circle to the segment is at least its radius
        double closest = 1e300;
        const Circles& c = sim.circles();
        for (size_t i = 0; i < c.size(); ++i) {
            const Vec2 e = plate.b - plate.a;
            const double t = std::clamp((c.position[i] - plate.a).dot(e) / e.dot(e), 0.0, 1.0);
            closest = std::min(closest, (c.position[i] - (plate.a + t * e)).norm() - c.radius[i]);
        }
        CHECK(closest >= -1e-15);
        CHECK(closest <= 1e-6); // and it reaches the pack: a grain is within 1 um of it
    }
    Simulation sim(p);
    sim.add_body({{Vec2{0, 0}, 40e-6}}, 2620);
    sim.add_body({{Vec2{1e-4, 0}, 40e-6}}, 2620);
    CHECK_THROWS_WITH(add_push_plate(sim, 0.2, 0.8, 30e-6, 0.5),
                      Catch::Contains("shear.plate_tilt") && Catch::Contains("0.4 rad"));
}

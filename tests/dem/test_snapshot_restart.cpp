// A run continued from a snapshot equals the uninterrupted run bit for bit (plastic history,
// shear springs, rolling moments, bonds, membrane, servo and prescribed walls, external loads);
// the options a snapshot keeps; the generation's walls kept for the shear stage.
#include "generate/sample.hpp"
#include "io/snapshot.hpp"
#include "measure/measurement_circle.hpp"
#include "walls/push_plate.hpp"

#include <catch2/catch.hpp>
#include <filesystem>

using namespace mush::dem;

namespace {

// The uninterrupted run and the one continued from its snapshot after `before` steps, both
// advanced `after` more steps: same positions, velocities, angles and spins.
bool continues_bit_for_bit(Simulation& sim, int before, int after,
                           const std::filesystem::path& snapshot) {
    sim.advance(before);
    io::write_snapshot(sim, snapshot);
    Simulation resumed = io::read_snapshot(snapshot);
    sim.advance(after);
    resumed.advance(after);
    bool same = resumed.time() == sim.time() && resumed.step_count() == sim.step_count();
    for (size_t b = 0; b < sim.bodies().size(); ++b)
        same = same && sim.bodies().position[b] == resumed.bodies().position[b] &&
               sim.bodies().velocity[b] == resumed.bodies().velocity[b] &&
               sim.bodies().angle[b] == resumed.bodies().angle[b] &&
               sim.bodies().angular_velocity[b] == resumed.bodies().angular_velocity[b];
    return same;
}

} // namespace

TEST_CASE("restart from a snapshot continues bit for bit") {
    SampleSpec spec;
    spec.scale = 0.12;
    spec.measurement_circles = 20;
    spec.shear.dt = 2e-4; // large step so contacts slide and yield within the test
    spec.shear.contact.kn_plastic = 1e-5;
    GenerationReport rep;
    Simulation sim = generate_sample(spec, rep);
    REQUIRE(rep.grains > 50);
    REQUIRE(sim.membrane_chain().size() > 10);
    add_push_plate(sim, 0.2, 0.8, 2e-3);
    std::vector<Vec2> f(sim.bodies().size(), Vec2{1e-10, -2e-10});
    std::vector<double> t(sim.bodies().size(), 1e-15);
    sim.set_external_loads(f, t);
    const auto dir = std::filesystem::temp_directory_path() / "mush_dem_restart_test";
    std::filesystem::create_directories(dir);
    CHECK(continues_bit_for_bit(sim, 300, 400, dir / "a.h5"));
    // The run has plastic contacts and sliding, so the history really was exercised.
    int plastic = 0;
    for (const auto& c : sim.contacts())
        plastic += c.residual_overlap > 0 ? 1 : 0;
    CHECK(plastic > 0);
    std::filesystem::remove_all(dir);
}

TEST_CASE("a snapshot written right after a restart keeps the walls' contact history") {
    // Read, write again before any step, read, run on: the same run. The walls' shear and
    // rolling history waits for the first rebuild after a restore, and was not written then
    // (the grains' was): the second restart lost it.
    SampleSpec spec;
    spec.scale = 0.12;
    spec.measurement_circles = 20;
    spec.shear.dt = 2e-4;
    GenerationReport rep;
    Simulation sim = generate_sample(spec, rep);
    add_push_plate(sim, 0.2, 0.8, 2e-3);
    const auto dir = std::filesystem::temp_directory_path() / "mush_dem_rewrite_test";
    std::filesystem::create_directories(dir);
    sim.advance(300);
    REQUIRE_FALSE(sim.wall_pair_states().empty()); // the plate's contacts slide
    io::write_snapshot(sim, dir / "a.h5");
    Simulation once = io::read_snapshot(dir / "a.h5");
    CHECK(once.wall_pair_states().size() == sim.wall_pair_states().size());
    io::write_snapshot(once, dir / "b.h5");
    Simulation twice = io::read_snapshot(dir / "b.h5");
    sim.advance(300);
    twice.advance(300);
    bool same = true;
    for (size_t b = 0; b < sim.bodies().size(); ++b)
        same = same && sim.bodies().position[b] == twice.bodies().position[b] &&
               sim.bodies().angular_velocity[b] == twice.bodies().angular_velocity[b];
    CHECK(same);
    std::filesystem::remove_all(dir);
}

TEST_CASE("a generated sample's packing fraction takes the contacts' overlaps out") {
    // The generation measures its packing after the shear-stage parameters are switched in,
    // when the contact list is empty until the next step: the lenses were not subtracted.
    SampleSpec spec;
    spec.scale = 0.12;
    spec.measurement_circles = 200;
    GenerationReport rep;
    Simulation sim = generate_sample(spec, rep);
    // The report's own circles: its diameter, centres over the compressed box (about the
    // pack's centroid), measured on the sample as it is saved and on a copy stepped once.
    Vec2 mid{0, 0};
    for (const auto& x : sim.bodies().position)
        mid += x;
    mid /= double(sim.bodies().size());
    Simulation probe = sim;
    probe.step();
    const Measurer on_sample(sim), on_probe(probe);
    const double D = rep.measurement_diameter;
    double without_lenses = 0, with_lenses = 0;
    const int n = 50;
    for (int k = 0; k < n; ++k) {
        const double u = (k % 7) / 6.0 - 0.5, v = (k / 7 % 7) / 6.0 - 0.5;
        const Vec2 c = mid + Vec2{(rep.box_width - D) * u, (rep.box_height - D) * v};
        without_lenses += on_sample.measure(c, 0.5 * D).packing_fraction / n;
        with_lenses += on_probe.measure(c, 0.5 * D).packing_fraction / n;
    }
    INFO("report " << rep.packing_fraction << ", without lenses " << without_lenses << ", with "
                   << with_lenses);
    REQUIRE(without_lenses - with_lenses > 0.003); // the generated pack overlaps
    CHECK(std::abs(rep.packing_fraction - with_lenses) < 0.25 * (without_lenses - with_lenses));
}

TEST_CASE("a snapshot keeps gravity, buoyancy and window friction for the restart") {
    SampleSpec spec;
    spec.scale = 0.12;
    spec.measurement_circles = 0;
    spec.shear.dt = 2e-4;
    GenerationReport rep;
    Simulation sim = generate_sample(spec, rep);
    add_push_plate(sim, 0.2, 0.8, 2e-3);
    Parameters p = sim.parameters();
    p.gravity = {0, -9.81};
    p.liquid_density = 2500; // kg/m^3: buoyancy
    p.window_friction = 340; // Pa s/m: 2 mu / h_f for mu 1.7e-3 Pa s, h_f 10 um
    p.membrane_relative = true;
    sim.set_parameters(p);
    const auto dir = std::filesystem::temp_directory_path() / "mush_dem_restart_window_test";
    std::filesystem::create_directories(dir);
    CHECK(continues_bit_for_bit(sim, 200, 300, dir / "b.h5"));
    const Parameters q = io::read_snapshot(dir / "b.h5").parameters();
    CHECK(q.window_friction == 340);
    CHECK(q.liquid_density == 2500);
    CHECK(q.gravity.y() == -9.81);
    CHECK(q.membrane_relative);
    std::filesystem::remove_all(dir);
}

TEST_CASE("the compression box's left and top walls can stay as fixed walls of the shear stage") {
    SampleSpec spec;
    spec.scale = 0.12;
    spec.measurement_circles = 0;
    spec.keep_left_wall = spec.keep_top_wall = true;
    GenerationReport rep;
    const Simulation sim = generate_sample(spec, rep);
    REQUIRE(sim.walls().size() == 2);
    double x_min = 1e300, y_max = -1e300;
    for (size_t c = 0; c < sim.circles().size(); ++c) {
        x_min = std::min(x_min, sim.circles().position[c].x() - sim.circles().radius[c]);
        y_max = std::max(y_max, sim.circles().position[c].y() + sim.circles().radius[c]);
    }
    for (const Wall& w : sim.walls()) {
        CHECK(w.mode == WallMode::Prescribed);
        CHECK(w.velocity == Vec2(0, 0));
    }
    const Wall& left = sim.walls()[0];
    const Wall& top = sim.walls()[1];
    CHECK(left.name == "left side wall");
    CHECK(left.inward_normal == Vec2(1, 0));
    // Touching the pack: at the end of compression the grains overlap the walls by up to 0.1 d.
    CHECK(left.a.x() == Approx(x_min).margin(0.15 * spec.mean_diameter));
    CHECK(top.name == "top wall");
    CHECK(top.inward_normal == Vec2(0, -1)); // not taken for the push plate (+y)
    CHECK(top.a.y() == Approx(y_max).margin(0.15 * spec.mean_diameter));
}

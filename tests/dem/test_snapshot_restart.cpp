// A run continued from a snapshot equals the uninterrupted run bit for bit (plastic history,
// shear springs, rolling moments, bonds, membrane, servo and prescribed walls, external loads).
#include "generate/sample.hpp"
#include "io/snapshot.hpp"
#include "walls/push_plate.hpp"

#include <catch2/catch.hpp>
#include <filesystem>

using namespace mush::dem;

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
    sim.advance(300);
    const auto dir = std::filesystem::temp_directory_path() / "mush_dem_restart_test";
    std::filesystem::create_directories(dir);
    io::write_snapshot(sim, dir / "a.h5");
    Simulation resumed = io::read_snapshot(dir / "a.h5");
    sim.advance(400);
    resumed.advance(400);
    REQUIRE(resumed.time() == sim.time());
    REQUIRE(resumed.step_count() == sim.step_count());
    bool same = true;
    for (size_t b = 0; b < sim.bodies().size(); ++b)
        same = same && sim.bodies().position[b] == resumed.bodies().position[b] &&
               sim.bodies().velocity[b] == resumed.bodies().velocity[b] &&
               sim.bodies().angle[b] == resumed.bodies().angle[b] &&
               sim.bodies().angular_velocity[b] == resumed.bodies().angular_velocity[b];
    CHECK(same);
    // The run has plastic contacts and sliding, so the history really was exercised.
    int plastic = 0;
    for (const auto& c : sim.contacts())
        plastic += c.residual_overlap > 0 ? 1 : 0;
    CHECK(plastic > 0);
    std::filesystem::remove_all(dir);
}

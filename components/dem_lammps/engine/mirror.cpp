#include "engine/mirror.hpp"

#include "engine/engine.hpp"
#include "simulation.hpp"

namespace mush::dem_lammps {

void mirror(const Engine& e, mush::dem::Simulation& sim) {
    auto& B = sim.mutable_bodies();
    auto& C = sim.mutable_circles();
    const DiskState& s = e.state();
    for (size_t i = 0; i < s.position.size(); ++i) {
        B.position[i] = s.position[i];
        B.velocity[i] = s.velocity[i];
        B.angle[i] = s.angle[i];
        B.angular_velocity[i] = s.angular_velocity[i];
        C.position[size_t(B.circle_begin[i])] = s.position[i];
    }
    const auto walls = e.walls();
    for (size_t w = 0; w < walls.size(); ++w) {
        auto& wall = sim.walls()[w];
        wall.a = walls[w].a;
        wall.b = walls[w].b;
        wall.velocity = walls[w].velocity;
        wall.contact_force = walls[w].force;
        wall.contact_count = walls[w].contacts;
        wall.target_stress = walls[w].target_stress;
    }
}

} // namespace mush::dem_lammps

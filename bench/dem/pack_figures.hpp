#pragma once
// Physical figures of a disk pack's state, computed the same way from either code's positions
// and velocities, so that the bench shows both codes ran the same physical system: kinetic
// energy, touching disk pairs, their mean overlap and mean normal force (linear law: k_n times
// the overlap, which needs no contact history), and disk-wall contacts.
#include "body/vec2.hpp"

#include <vector>

namespace mush::bench {

struct DiskState {
    std::vector<mush::dem::Vec2> position, velocity; // m, m/s
    std::vector<double> angular_velocity;            // rad/s
};

struct BoxWalls {
    double left = 0, right = 0, bottom = 0, top = 0; // m
};

struct PackFigures {
    double kinetic_energy = 0;    // J, translation + rotation (I = m r^2 / 2)
    long disk_contacts = 0;       // touching disk pairs
    long wall_contacts = 0;       // disks touching a wall
    double mean_overlap = 0;      // m, over touching disk pairs
    double mean_normal_force = 0; // N, k_n times the mean overlap
    double coordination = 0;      // 2 * disk_contacts / disks
};

PackFigures pack_figures(const DiskState& state, const std::vector<double>& radius,
                         const std::vector<double>& mass, const BoxWalls& walls, double kn);

// Largest distance between the two states' disk centres, m.
double max_position_difference(const DiskState& a, const DiskState& b);

} // namespace mush::bench

#pragma once
// A dense 2D pack of disks for the cross-code bench (mush against LAMMPS on the same contacts):
// the given radii (the circles of the clump pack, so the sizes are the same 15,690 circles) on a
// square lattice in a box, compressed by four servo walls to a target 2D stress with a stiff
// linear law and local damping (as mush's sample generation compresses its clumps), then the
// walls are fixed, every stiffness is scaled to the timed law (all forces scale together, so the
// pack stays balanced), the generation's shear history is dropped and every disk gets a random
// velocity (zero mean) so that contacts slide and the history code runs.
#include "simulation.hpp"

#include <cstdint>
#include <vector>

namespace mush::bench {

struct DiskPackSpec {
    std::vector<double> radii;        // m, one disk each
    double density = 2625;            // kg/m^3 (mass = rho pi r^2 t)
    double thickness = 1;             // m, out of plane (PFC2D's 1 m)
    double target_stress = 500;       // N/m on each wall at the end of compression
    double kn_generation = 1e4;       // N/m, grain-grain during compression
    double friction_generation = 0.1; // mu during compression
    double servo_max_speed = 0.05;    // m/s
    int64_t max_steps = 30000;        // compression steps at most
    double settle_speed = 1e-4;       // m/s: compression ends when slower and walls on target
    // The timed run: linear law (no plasticity, no rolling resistance), fixed walls.
    mush::dem::Parameters timed;
    double shake_speed = 1e-4; // m/s, each velocity component uniform in [-s, s]
    uint64_t seed = 7;
};

struct DiskPackReport {
    int64_t steps = 0; // compression steps run
    bool settled = false;
    double seconds = 0;                              // wall time of the compression
    double box_width = 0, box_height = 0;            // m, between the walls
    double packing = 0;                              // disk area / box area
    double wall_stress_min = 0, wall_stress_max = 0; // N/m at the end of compression
};

// The pack, ready for the timed run: fixed walls 0 bottom, 1 right, 2 top, 3 left; parameters
// spec.timed; velocities shaken; no contact history.
mush::dem::Simulation make_disk_pack(const DiskPackSpec& spec, DiskPackReport& report);

} // namespace mush::bench

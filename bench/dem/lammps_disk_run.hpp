#pragma once
// The disk pack of the bench run by LAMMPS (Debian's liblammps-dev, one MPI rank, no OPENMP
// package) through its C library interface: the same disks (positions, velocities, radii,
// masses), walls and linear contact law as mush's run, with pair gran/hooke/history, fix
// wall/gran hooke/history planes, fix nve/sphere disc, fix enforce2d, units si. Nothing else
// runs inside LAMMPS (no fix external): it is timed as a LAMMPS user would run it.
#include "pack_figures.hpp"
#include "simulation.hpp"

#include <string>
#include <vector>

namespace mush::bench {

struct LammpsDiskRun {
    double seconds = 0; // wall time of the timed steps
    long steps = 0;
    double particle_steps_per_s = 0;
    long contacts = 0;              // touching disk pairs by LAMMPS's compute contact/atom
    long neighbour_builds = 0;      // LAMMPS neighbour-list builds in the timed steps
    int version = 0;                // LAMMPS version date
    DiskState state;                // after warm-up + timed steps, body order
    std::vector<std::string> input; // every LAMMPS command given (an in.lammps for its users)
};

// The pack as make_disk_pack leaves it (fixed axis-aligned walls 0 bottom, 1 right, 2 top,
// 3 left; the linear law of its parameters; no rolling resistance). log_path: LAMMPS's log.
LammpsDiskRun run_lammps_disks(const mush::dem::Simulation& pack, long warmup_steps, long steps,
                               const std::string& log_path);

} // namespace mush::bench

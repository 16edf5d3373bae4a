#pragma once
// Copies the LAMMPS engine's state into the mush-dem Simulation the sample was read into, so
// that mush-dem-lammps writes mush-dem's snapshots (io/snapshot.hpp, XDMF) and analyses read
// them unchanged: the disks' position, velocity, angle and spin; the walls' ends, velocity,
// force, contact count and servo target. Contacts are not copied: LAMMPS keeps them, so a
// snapshot's /contacts is empty.
namespace mush::dem {
class Simulation;
}

namespace mush::dem_lammps {

class Engine;

void mirror(const Engine& e, mush::dem::Simulation& sim);

} // namespace mush::dem_lammps

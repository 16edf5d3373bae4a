#pragma once
// mush-dem-lammps run.mode = column: the disk column of coupled.consolidation
// (coupler/validation/consolidation.hpp) with LAMMPS as the engine: mush-dem's column.* keys
// and outputs (summary figures initial_height_m, oedometric_modulus_N_per_m, oedometric_strain,
// packing_fraction; column.h5; column_series.dat; final.h5).
namespace mush {
class Options;
}

namespace mush::dem_lammps::app {

int column_command(const mush::Options& o);

} // namespace mush::dem_lammps::app

#pragma once
// The column.* keys of the disk column (generate/disk_column.hpp and its load, consolidate and
// hold stages), declared and read once for every DEM engine that runs it (mush-dem,
// mush-dem-lammps): a swapped engine reads the same INI into the same generation.
#include "generate/disk_column.hpp"

namespace mush {
class Options;
}

namespace mush::dem {

void declare_column_options(mush::Options& o);

// The column's contact model: linear, frictionless walls, no rolling resistance (column.kn,
// kn_wall, kappa, friction), the grains' thickness and the time-step safety factor from dem.*.
Parameters column_parameters(const mush::Options& o);

// The generation: column.disks, width, diameters, density, packing, preload, servo speed,
// settle damping, speed and step limit, seed; the contacts of column_parameters.
DiskColumnSpec column_spec(const mush::Options& o);

} // namespace mush::dem

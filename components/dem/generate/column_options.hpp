#pragma once
// The column.* keys of the disk column (generate/disk_column.hpp and its load, consolidate and
// hold stages), declared once for every DEM engine that runs it (mush-dem, mush-dem-lammps): a
// swapped engine reads the same INI.
namespace mush {
class Options;
}

namespace mush::dem {

void declare_column_options(mush::Options& o);

} // namespace mush::dem

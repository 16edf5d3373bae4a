#pragma once
// Gnuplot maps in run directories: the data (.dat, a decimated matrix) and the script (.gp) are
// kept beside the PNG so users can redraw. gnuplot missing or failing only loses the PNG.
#include "common/run_directory.hpp"
#include "image/image.hpp"

#include <string>

namespace mush::analysis::cli {

// Writes NAME.dat (every `step`-th pixel, NaN as "nan"), NAME.gp and, when gnuplot runs, NAME.png.
// Returns true if the PNG was made.
bool plot_map(RunDirectory& rd, const std::string& name, const Image& im, int step,
              const std::string& title, const std::string& cb_label, double pixel_size_m);

} // namespace mush::analysis::cli

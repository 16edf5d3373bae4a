#pragma once
// Plots are drawn by gnuplot (pngcairo) from data files the run keeps: the .gp script is written
// beside the data, so a user can edit and redraw it (`gnuplot NAME.gp`).
#include <filesystem>
#include <string>

namespace mush {

// Writes `<dir>/<name>.gp` (which must set its own output to <name>.png) and runs gnuplot in
// `dir`. Returns false (with a log-worthy reason in `why`) when gnuplot is missing or fails:
// a plot is never worth failing a run for.
bool draw_plot(const std::filesystem::path& dir, const std::string& name, const std::string& script,
               std::string* why = nullptr);

// The common preamble: pngcairo terminal of the given size, output <name>.png, grid.
std::string gnuplot_preamble(const std::string& name, int width = 900, int height = 600);

} // namespace mush

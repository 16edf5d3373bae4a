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

// gnuplot lines for a logarithmic x axis over [lo, hi] (the data's range, > 0): log scale, the
// range fixed to the data with 5% margins, and tics at 1..9 x each decade it spans (1, 2, 5 over
// more than one decade) labelled "k x 10^e". gnuplot's own log axis labels decades only, so
// data within one decade (a measurement circle's p' from 5e-5 to 9e-5 N/m) got no label at
// all and an axis stretched to the decades around it. Without a positive finite range: just
// the log scale.
std::string gnuplot_log_x_axis(double lo, double hi);

} // namespace mush

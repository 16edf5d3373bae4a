#pragma once
// What holds the sample against the push plate. mush-dem's timeseries.csv carries, per row, the
// y-forces on the grains from the plate (plate_fy_N), the membrane constraint (membrane_fy_N:
// F_N on every membrane grain moving outward, the paper's Fig. 1h), the other walls
// (other_walls_fy_N: D's side wall) and the liquid (liquid_fy_N), all in N at the DEM's
// thickness. In a quasi-static push they balance (Newton: their sum is the rate of change of
// the grains' momentum), and their shares say what the plate works against: a membrane that
// yields at a fixed F_N per grain gives a constant resistance, the liquid's grows with the
// speed of the grains relative to it.
#include "paper/run_inputs.hpp"

#include <optional>
#include <vector>

namespace mush::analysis::paper {

struct ForceBalance {
    // Means over bins of plate travel (bin centres in mean diameters; forces in N).
    std::vector<double> u_over_d, plate_N, membrane_N, walls_N, liquid_N;
    // Over the late half of the travel: the plate's mean push (N) and the part of it each
    // reaction carries (-reaction / push: 1 would be all of it), and the imbalance
    // (sum of all four / push), a check of Newton's law on the data.
    double late_plate_N = 0;
    double share_membrane = 0, share_liquid = 0, share_walls = 0, imbalance = 0;
};

// Empty when the time series lacks the columns (runs before 2026-12-23, other DEM executables)
// or has no row with the plate pushing. bin_d: the bin width in mean diameters.
std::optional<ForceBalance> force_balance(const TimeSeries& ts, double d_mean_m,
                                          double bin_d = 0.5);

} // namespace mush::analysis::paper

#pragma once
// A 2D grain state: circles (centre, radius) in metres, as the DEM writes them in its snapshot
// HDF5 (/circles/position [m, 2] m, /circles/radius [m] m), or made here for tests.
#include <cstdint>
#include <filesystem>
#include <functional>
#include <vector>

namespace mush::analysis {

struct GrainState {
    std::vector<double> x, y, r; // m
    double time_s = 0;
    size_t size() const { return r.size(); }
    // Area of the circles (m^2), overlaps counted twice.
    double total_area() const;
};

// Reads /circles/position and /circles/radius (and the `time` attribute of the file or of
// /circles when present). InputError names the file and the dataset when something is missing.
GrainState read_dem_snapshot(const std::filesystem::path& path);
// Writes the same schema (for tests and for synthetic states).
void write_grain_snapshot(const std::filesystem::path& path, const GrainState& g);

// Random sequential addition of non-overlapping disks in [0, w] x [0, h] (m): radii uniform in
// mean_r * [1 - spread, 1 + spread], added until `area_fraction` or `max_attempts` failures in
// a row. Deterministic for a seed.
GrainState random_disks(double w, double h, double mean_r, double spread, double area_fraction,
                        uint64_t seed, int max_attempts = 20000);

// Moves every centre by disp(x, y) -> (dx, dy) (m), radii unchanged (rigid grains).
GrainState displaced(const GrainState& g,
                     const std::function<void(double, double, double&, double&)>& disp);

} // namespace mush::analysis

#pragma once
// The LBM liquid fields the coupled run writes (lbm/fields_<step>.h5, read with h5io; the
// analysis never links LBM code): row-major [ny][nx], node (i, j) at
// (origin + (i + 1/2) dx, origin + (j + 1/2) dx) in the DEM frame, origin from coupler.ini.
// Eq. 13: the mean liquid pressure change over the nodes inside the DEM assembly.
#include "paper/assembly_area.hpp"

#include <cstdint>
#include <filesystem>
#include <vector>

namespace mush::analysis::paper {

struct LiquidField {
    size_t nx = 0, ny = 0;
    double dx = 0;                     // m
    double origin_x = 0, origin_y = 0; // m, DEM frame of the lattice corner
    double time_s = 0;
    long step = 0;
    std::vector<double> pressure_change; // Pa, [ny*nx]
    std::vector<double> velocity;        // m/s, [ny*nx*2]
    std::vector<uint8_t> node_kind;      // mush::exchange::NodeKind, [ny*nx]
    double node_x(size_t i) const { return origin_x + (double(i) + 0.5) * dx; }
    double node_y(size_t j) const { return origin_y + (double(j) + 0.5) * dx; }
};

// InputError names the file and the dataset when something is missing or mis-shaped.
LiquidField read_liquid_field(const std::filesystem::path& path, double origin_x, double origin_y);

// 1 for nodes whose centre lies inside the polygon (even-odd rule, scanline per row), else 0.
std::vector<uint8_t> polygon_mask(const LiquidField& f, const std::vector<Point2>& polygon);

struct MeanPressure {
    double mean_Pa = 0;
    long nodes = 0; // N_node of Eq. 13
};

// Eq. 13 over the liquid nodes inside the polygon.
MeanPressure mean_pressure_change(const LiquidField& f, const std::vector<Point2>& polygon);

// |u| / plate speed at every node (Fig. 12); NaN at nodes that carry no liquid.
std::vector<double> speed_over_plate_speed(const LiquidField& f, double plate_speed_m_s);

} // namespace mush::analysis::paper

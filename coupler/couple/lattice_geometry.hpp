#pragma once
// Where the lattice sits in the DEM's world: the domain's lower-left corner is at (origin_x,
// origin_y) and node (i, j) at the centre of its cell, (origin_x + (i + 1/2) dx, ...), as the LBM
// places them. Arrays are row-major [j][i] (y slowest).
#include <cstddef>

namespace mush::coupler {

struct LatticeGeometry {
    size_t nx = 0, ny = 0;
    double dx = 0;       // m
    double origin_x = 0; // m, lower-left corner of the lattice domain
    double origin_y = 0;
    double node_x(size_t i) const { return origin_x + (static_cast<double>(i) + 0.5) * dx; }
    double node_y(size_t j) const { return origin_y + (static_cast<double>(j) + 0.5) * dx; }
    size_t nodes() const { return nx * ny; }
};

} // namespace mush::coupler

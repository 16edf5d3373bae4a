#pragma once
// Where the lattice sits in the DEM's world: node (i, j) is at (origin_x + i dx, origin_y + j dx),
// and owns the square cell of side dx centred there. Arrays are row-major [j][i] (y slowest).
#include <cstddef>

namespace mush::coupler {

struct LatticeGeometry {
    size_t nx = 0, ny = 0;
    double dx = 0;            // m
    double origin_x = 0;      // m, position of node (0, 0)
    double origin_y = 0;
    double node_x(size_t i) const { return origin_x + static_cast<double>(i) * dx; }
    double node_y(size_t j) const { return origin_y + static_cast<double>(j) * dx; }
    size_t nodes() const { return nx * ny; }
};

} // namespace mush::coupler

#pragma once
// Solid fraction of disks on the lattice: the fraction of each node's dx x dx cell covered by the
// disk, estimated on an s x s sub-grid of the cell (s = 16 gives the area to ~0.1% of a cell).
// Positions are in m from the lower-left domain corner; node (x, y) covers
// [x dx, (x+1) dx] x [y dx, (y+1) dx].
#include <cstddef>
#include <vector>

namespace mush::lbm {

struct Disk {
    double x = 0, y = 0; // centre, m
    double radius = 0;   // m
    double vx = 0, vy = 0; // translational velocity, m/s
    double omega = 0;      // angular velocity, rad/s (u_s = v + omega x r)
};

// Adds the coverage of `disk` to eps (clamped to 1) and writes its velocity into u_s at the
// covered nodes ([ny*nx], [ny*nx*2]). With periodic_x/y the disk wraps across the edges.
void add_disk(const Disk& disk, size_t nx, size_t ny, double dx, bool periodic_x, bool periodic_y,
              std::vector<double>& eps, std::vector<double>& solid_velocity, int subsamples = 16);

// Node kinds: marks nodes whose centre lies inside the disk (staircase bounce-back obstacle).
// Returns the row-major indices of those nodes.
std::vector<size_t> nodes_inside(const Disk& disk, size_t nx, size_t ny, double dx);

} // namespace mush::lbm

#pragma once
// Exact area of a disc inside axis-aligned rectangles, in closed form (no sampling error).
#include <span>
#include <vector>

namespace mush::coupler {

// Area of the disc of radius r centred at (cx, cy) inside [x0, x1] x [y0, y1].
double circle_rectangle_area(double cx, double cy, double r, double x0, double x1, double y0,
                             double y1);

// The areas of one disc inside every cell of a grid block: columns bounded by xs[0..nx],
// rows by ys[0..ny]. The transcendental parts are computed once per grid line, not per cell,
// so a block costs O(nx + ny) square roots and arcsines. out[j * nx + i] for cell (i, j).
// `scratch` holds the per-line tables between calls (one per thread): no allocation per disc.
struct GridAreaScratch {
    std::vector<double> X, gX, Y, XC, gm, gp, corner;
};
void circle_grid_areas(double cx, double cy, double r, const std::vector<double>& xs,
                       const std::vector<double>& ys, std::vector<double>& out,
                       GridAreaScratch& scratch);
void circle_grid_areas(double cx, double cy, double r, const std::vector<double>& xs,
                       const std::vector<double>& ys, std::vector<double>& out);
// The same into out[0 .. nx * ny): a slot the caller owns (the mapping's per-circle areas),
// the grid lines a view into the caller's tables (the lattice's cell edges).
void circle_grid_areas(double cx, double cy, double r, std::span<const double> xs,
                       std::span<const double> ys, double* out, GridAreaScratch& scratch);

} // namespace mush::coupler

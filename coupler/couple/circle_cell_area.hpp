#pragma once
// Exact area of a disc inside an axis-aligned rectangle, in closed form (no sampling error).
namespace mush::coupler {

// Area of the disc of radius r centred at (cx, cy) inside [x0, x1] x [y0, y1].
double circle_rectangle_area(double cx, double cy, double r, double x0, double x1, double y0,
                             double y1);

} // namespace mush::coupler

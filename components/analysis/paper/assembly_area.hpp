#pragma once
// The sample area of Eq. 12: the polygon through the centroids of the membrane (surface-bonded)
// grains minus the push plate's penetration area, and eps_vol = ln(A_def / A).
//
// The penetration area is taken as the part of the membrane polygon that lies inside the
// rectangle the plate front has swept, [x_a, x_b] x [y_0, y_front(t)]. While the membrane wraps
// over the plate (the usual case: the bonded grains above the plate ride on it) that part is
// zero, because the polygon is already dented by the plate; if the plate cuts through the
// membrane (broken bonds, grains slid aside) it is the area the plate occupies inside the
// polygon. Either way the plate's area is removed exactly once.
#include <vector>

namespace mush::analysis::paper {

struct Point2 {
    double x = 0, y = 0;
};

// Signed area (shoelace), m^2: positive for a counter-clockwise polygon.
double signed_polygon_area(const std::vector<Point2>& polygon);

// Area of the polygon (any orientation; simple, not necessarily convex) inside the axis-aligned
// rectangle [x0, x1] x [y0, y1], m^2. Zero if the rectangle is empty.
double polygon_area_inside_rectangle(const std::vector<Point2>& polygon, double x0, double x1,
                                     double y0, double y1);

struct PlateFootprint {
    double x_left = 0, x_right = 0; // m, plate front ends
    double y_start = 0;             // m, front height at u_y = 0
    double y_front = 0;             // m, front height now
};

struct AssemblyArea {
    double polygon = 0;     // m^2, |area| of the membrane polygon
    double penetration = 0; // m^2, polygon area inside the plate's swept rectangle
    double area() const { return polygon - penetration; }
};

AssemblyArea assembly_area(const std::vector<Point2>& membrane_centroids, const PlateFootprint& p);

// True if the whole disk of radius r about (cx, cy) lies inside the polygon (even-odd rule for
// the centre, then its distance to every edge >= r). A measurement circle that sticks out of the
// assembly averages over the outside too: its e and stresses are diluted.
bool disk_inside_polygon(const std::vector<Point2>& polygon, double cx, double cy, double r);

// Exact area of the part of the disk of radius r about (cx, cy) inside the polygon (simple, any
// orientation, not necessarily convex), m^2: per edge the signed area of the disk's part of
// the triangle (centre, edge), a triangle where the edge runs inside the disk and a sector
// where it runs outside.
double disk_polygon_area(const std::vector<Point2>& polygon, double cx, double cy, double r);

struct Disk {
    double x = 0, y = 0, r = 0; // m
};

// Area of the union of `grains` that lies inside the disk (cx, cy, r) and outside the polygon,
// m^2, counted on a square raster of `raster` x `raster` points over the disk's box (the
// union's overlaps counted once). It is the grain material beyond the membrane polygon (the
// outer halves of the membrane grains) that a measurement circle sticking out of the sample
// covers: small against the circle, so the raster's error on it is small against the whole.
double grain_area_outside_polygon(const std::vector<Point2>& polygon, double cx, double cy,
                                  double r, const std::vector<Disk>& grains, int raster = 400);

// Eq. 12.
double volumetric_strain(double area_deformed, double area_initial);

} // namespace mush::analysis::paper

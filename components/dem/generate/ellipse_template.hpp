#pragma once
// Grain templates: an ellipse (from measured major/minor axes, as the paper fitted to 120 grains)
// becomes two equal overlapping circles on its major axis. The fit keeps the ellipse's length
// (circle centres at +-c with c + r = a, so the tips coincide) and its area (the union of the two
// circles equals pi a b, solved for r with GSL's Brent root finder). The width then comes out
// 2r instead of 2b, and the shape error is measured as the area of the symmetric difference
// between the ellipse and the two circles, relative to the ellipse area.
#include "body/clump_geometry.hpp"

#include <string>
#include <vector>

namespace mush::dem {

struct Ellipse {
    double major, minor; // m, full axis lengths (2a, 2b)
};

struct TwoCircleTemplate {
    double radius;          // m, r of both circles
    double half_separation; // m, c: centres at (-c, 0) and (+c, 0) in the body frame
    double ellipse_area;    // m^2, pi a b
    double union_area;      // m^2, of the two circles
    double shape_error;     // symmetric-difference area / ellipse area
    std::vector<CircleShape> circles(const Vec2& center, double angle) const;
};

TwoCircleTemplate fit_two_circles(const Ellipse& e);

// Reads "major,minor" rows (m; a header line is allowed) from a CSV file.
std::vector<Ellipse> read_ellipse_csv(const std::string& path);

// Groups measured ellipses into n templates of similar size (sorted by area, equal groups,
// mean axes per group), as the paper made 20 templates from 120 grains.
std::vector<Ellipse> group_into_templates(std::vector<Ellipse> grains, int n_templates);

} // namespace mush::dem

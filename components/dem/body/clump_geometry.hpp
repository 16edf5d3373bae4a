#pragma once
// Exact area, centroid and polar moment of a union of circles (a clump), counting each pairwise
// lens overlap once. Exact for any set of circles in which no point lies in three circles (the
// two-circle grains of the paper, chains of circles); such triple overlaps are refused.
#include "body/vec2.hpp"

#include <vector>

namespace mush::dem {

struct CircleShape {
    Vec2 center;   // m
    double radius; // m
};

struct AreaMoments {
    double area = 0;   // m^2
    Vec2 centroid{0, 0}; // m
    double polar_about_centroid = 0; // m^4: integral of |x - centroid|^2 over the area
};

// Moments of the lens (intersection) of two circles; zero area when they do not overlap.
AreaMoments lens_moments(const CircleShape& a, const CircleShape& b);

// Moments of the union. Throws InputError when three circles share a point.
AreaMoments union_moments(const std::vector<CircleShape>& circles);

} // namespace mush::dem

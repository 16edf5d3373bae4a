#include "body/clump_geometry.hpp"

#include "common/error.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace mush::dem {

namespace {

// A circular segment: the part of a circle (radius r, centre origin) beyond the chord x = d,
// d in [-r, r]. Area, first moment along x and polar moment about the circle's centre.
struct Segment {
    double area, first_x, polar;
};

Segment segment(double r, double d) {
    d = std::clamp(d, -r, r);
    const double h = std::sqrt(std::max(0.0, r * r - d * d));
    const double alpha = std::acos(d / r);
    Segment s;
    s.area = r * r * alpha - d * h;
    s.first_x = 2.0 / 3.0 * h * h * h;
    // Sector of half-angle alpha minus the triangle (centre, chord ends); signed for d < 0.
    s.polar = 0.5 * r * r * r * r * alpha - d * h * (2 * r * r + d * d - h * h) / 6.0;
    return s;
}

AreaMoments disk(const CircleShape& c) {
    const double a = std::numbers::pi * c.radius * c.radius;
    return {a, c.center, 0.5 * a * c.radius * c.radius};
}

// Combines moments: sign +1 adds a region, -1 removes one (inclusion-exclusion).
struct Accumulator {
    double area = 0;
    Vec2 first{0, 0};
    double second = 0; // polar moment about the origin
    void add(const AreaMoments& m, double sign) {
        area += sign * m.area;
        first += sign * m.area * m.centroid;
        second += sign * (m.polar_about_centroid + m.area * m.centroid.squaredNorm());
    }
    AreaMoments result() const {
        AreaMoments m;
        m.area = area;
        m.centroid = first / area;
        m.polar_about_centroid = second - area * m.centroid.squaredNorm();
        return m;
    }
};

} // namespace

AreaMoments lens_moments(const CircleShape& a, const CircleShape& b) {
    const Vec2 delta = b.center - a.center;
    const double D = delta.norm();
    if (D >= a.radius + b.radius)
        return {};
    if (D <= std::fabs(a.radius - b.radius)) // one inside the other: the lens is the smaller one
        return disk(a.radius <= b.radius ? a : b);
    const Vec2 axis = delta / D;
    // Chord position measured from a's centre along the axis.
    const double x = (D * D + a.radius * a.radius - b.radius * b.radius) / (2 * D);
    const Segment sa = segment(a.radius, x);     // part of a beyond the chord (towards b)
    const Segment sb = segment(b.radius, D - x); // part of b beyond the chord (towards a)
    AreaMoments ma{sa.area, a.center + axis * (sa.first_x / sa.area),
                   sa.polar - sa.first_x * sa.first_x / sa.area};
    AreaMoments mb{sb.area, b.center - axis * (sb.first_x / sb.area),
                   sb.polar - sb.first_x * sb.first_x / sb.area};
    Accumulator acc;
    if (sa.area > 0)
        acc.add(ma, 1);
    if (sb.area > 0)
        acc.add(mb, 1);
    if (acc.area <= 0)
        return {};
    return acc.result();
}

AreaMoments union_moments(const std::vector<CircleShape>& circles) {
    if (circles.empty())
        throw InputError("a clump needs at least one circle");
    Accumulator acc;
    for (const auto& c : circles) {
        if (!(c.radius > 0))
            throw InputError("clump circle radius must be > 0, got " + std::to_string(c.radius));
        acc.add(disk(c), 1);
    }
    for (size_t i = 0; i < circles.size(); ++i)
        for (size_t j = i + 1; j < circles.size(); ++j) {
            const AreaMoments lens = lens_moments(circles[i], circles[j]);
            if (lens.area <= 0)
                continue;
            for (size_t k = j + 1; k < circles.size(); ++k) {
                // A triple point exists if the lens of i,j reaches into k: test the lens
                // corners and centroid and the closest points (exact enough as a refusal).
                const double dk = (lens.centroid - circles[k].center).norm();
                const Vec2 dij = circles[j].center - circles[i].center;
                const double D = dij.norm();
                bool triple = dk < circles[k].radius;
                if (D > 0 && !triple) {
                    const double x = (D * D + circles[i].radius * circles[i].radius -
                                      circles[j].radius * circles[j].radius) /
                                     (2 * D);
                    const double h = std::sqrt(std::max(
                        0.0, circles[i].radius * circles[i].radius - x * x));
                    const Vec2 u = dij / D;
                    const Vec2 p = circles[i].center + u * x;
                    triple = (p + perp(u) * h - circles[k].center).norm() < circles[k].radius ||
                             (p - perp(u) * h - circles[k].center).norm() < circles[k].radius;
                }
                if (triple)
                    throw InputError("clump circles " + std::to_string(i) + ", " +
                                     std::to_string(j) + " and " + std::to_string(k) +
                                     " overlap in one region; exact union moments need at "
                                     "most pairwise overlaps");
            }
            acc.add(lens, -1);
        }
    return acc.result();
}

} // namespace mush::dem

#include "paper/assembly_area.hpp"

#include "common/error.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

namespace mush::analysis::paper {

double signed_polygon_area(const std::vector<Point2>& p) {
    double a = 0;
    for (size_t i = 0, n = p.size(); i < n; ++i) {
        const Point2& u = p[i];
        const Point2& v = p[(i + 1) % n];
        a += u.x * v.y - v.x * u.y;
    }
    return 0.5 * a;
}

namespace {
// One Sutherland-Hodgman pass: keeps the part of `in` where inside(p) holds, the boundary being
// the line where `side(p)` = 0 (side > 0 inside). Clipping by a convex region keeps the area
// exact for any simple subject polygon (a concave subject may gain zero-area slivers along the
// clip edge, which add nothing to the shoelace sum).
template <typename Side>
std::vector<Point2> clip(const std::vector<Point2>& in, Side side) {
    std::vector<Point2> out;
    const size_t n = in.size();
    for (size_t i = 0; i < n; ++i) {
        const Point2& a = in[i];
        const Point2& b = in[(i + 1) % n];
        const double sa = side(a), sb = side(b);
        if (sa >= 0)
            out.push_back(a);
        if ((sa >= 0) != (sb >= 0)) {
            const double t = sa / (sa - sb);
            out.push_back({a.x + t * (b.x - a.x), a.y + t * (b.y - a.y)});
        }
    }
    return out;
}
} // namespace

double polygon_area_inside_rectangle(const std::vector<Point2>& poly, double x0, double x1,
                                     double y0, double y1) {
    if (!(x1 > x0) || !(y1 > y0) || poly.size() < 3)
        return 0;
    auto p = clip(poly, [&](const Point2& q) { return q.x - x0; });
    p = clip(p, [&](const Point2& q) { return x1 - q.x; });
    p = clip(p, [&](const Point2& q) { return q.y - y0; });
    p = clip(p, [&](const Point2& q) { return y1 - q.y; });
    return p.size() < 3 ? 0 : std::abs(signed_polygon_area(p));
}

AssemblyArea assembly_area(const std::vector<Point2>& m, const PlateFootprint& p) {
    if (m.size() < 3)
        throw InputError("assembly area: the membrane has " + std::to_string(m.size()) +
                         " grains (need at least 3 for a polygon)");
    AssemblyArea a;
    a.polygon = std::abs(signed_polygon_area(m));
    a.penetration = polygon_area_inside_rectangle(m, p.x_left, p.x_right, p.y_start, p.y_front);
    return a;
}

bool disk_inside_polygon(const std::vector<Point2>& poly, double cx, double cy, double r) {
    const size_t n = poly.size();
    if (n < 3)
        return false;
    bool inside = false;
    for (size_t i = 0; i < n; ++i) {
        const Point2& a = poly[i];
        const Point2& b = poly[(i + 1) % n];
        if ((a.y <= cy) != (b.y <= cy) && cx < a.x + (cy - a.y) / (b.y - a.y) * (b.x - a.x))
            inside = !inside;
        // Distance from the centre to segment ab.
        const double ex = b.x - a.x, ey = b.y - a.y, l2 = ex * ex + ey * ey;
        const double t =
            l2 > 0 ? std::clamp(((cx - a.x) * ex + (cy - a.y) * ey) / l2, 0.0, 1.0) : 0;
        if (std::hypot(a.x + t * ex - cx, a.y + t * ey - cy) < r)
            return false;
    }
    return inside;
}

namespace {
// Signed area of the disk (centre at the origin, radius r) inside the triangle (0, a, b).
double disk_triangle_area(Point2 a, Point2 b, double r) {
    const double r2 = r * r;
    // Where the segment a + t (b - a), t in [0, 1], crosses the circle.
    const double dx = b.x - a.x, dy = b.y - a.y;
    const double A = dx * dx + dy * dy, B = a.x * dx + a.y * dy, C = a.x * a.x + a.y * a.y - r2;
    std::vector<double> ts = {0.0};
    if (A > 0) {
        const double disc = B * B - A * C;
        if (disc > 0) {
            const double sq = std::sqrt(disc);
            for (const double t : {(-B - sq) / A, (-B + sq) / A})
                if (t > 0 && t < 1)
                    ts.push_back(t);
        }
    }
    ts.push_back(1.0);
    double area = 0;
    for (size_t k = 0; k + 1 < ts.size(); ++k) {
        const Point2 p{a.x + ts[k] * dx, a.y + ts[k] * dy};
        const Point2 q{a.x + ts[k + 1] * dx, a.y + ts[k + 1] * dy};
        const double tm = 0.5 * (ts[k] + ts[k + 1]);
        const double mx = a.x + tm * dx, my = a.y + tm * dy;
        const double cross = p.x * q.y - p.y * q.x;
        if (mx * mx + my * my <= r2)
            area += 0.5 * cross; // the piece runs inside the disk: a triangle
        else
            area += 0.5 * r2 * std::atan2(cross, p.x * q.x + p.y * q.y); // outside: a sector
    }
    return area;
}

} // namespace

double disk_polygon_area(const std::vector<Point2>& poly, double cx, double cy, double r) {
    if (poly.size() < 3 || !(r > 0))
        return 0;
    double a = 0;
    for (size_t i = 0, n = poly.size(); i < n; ++i)
        a += disk_triangle_area({poly[i].x - cx, poly[i].y - cy},
                                {poly[(i + 1) % n].x - cx, poly[(i + 1) % n].y - cy}, r);
    return std::abs(a);
}

double grain_area_outside_polygon(const std::vector<Point2>& poly, double cx, double cy, double r,
                                  const std::vector<Disk>& grains, int raster) {
    if (poly.size() < 3 || !(r > 0) || raster < 1)
        return 0;
    std::vector<Disk> near;
    for (const Disk& g : grains)
        if (std::hypot(g.x - cx, g.y - cy) < r + g.r)
            near.push_back(g);
    const double h = 2 * r / raster;
    long hits = 0;
    std::vector<double> cross; // the row's crossings of the polygon (even-odd rule)
    for (int j = 0; j < raster; ++j) {
        const double y = cy - r + (j + 0.5) * h;
        cross.clear();
        for (size_t e = 0, n = poly.size(); e < n; ++e) {
            const Point2& a = poly[e];
            const Point2& b = poly[(e + 1) % n];
            if ((a.y <= y) != (b.y <= y))
                cross.push_back(a.x + (y - a.y) / (b.y - a.y) * (b.x - a.x));
        }
        std::sort(cross.begin(), cross.end());
        size_t left = 0; // crossings left of x
        for (int i = 0; i < raster; ++i) {
            const double x = cx - r + (i + 0.5) * h;
            while (left < cross.size() && cross[left] <= x)
                ++left;
            const bool in_polygon = (cross.size() - left) % 2 == 1;
            if ((x - cx) * (x - cx) + (y - cy) * (y - cy) > r * r || in_polygon)
                continue;
            for (const Disk& g : near)
                if ((x - g.x) * (x - g.x) + (y - g.y) * (y - g.y) < g.r * g.r) {
                    ++hits;
                    break;
                }
        }
    }
    return double(hits) * h * h;
}

double volumetric_strain(double area_deformed, double area_initial) {
    if (!(area_deformed > 0) || !(area_initial > 0))
        throw InputError(
            "volumetric strain: areas must be positive (A_def = " + std::to_string(area_deformed) +
            ", A = " + std::to_string(area_initial) + " m^2)");
    return std::log(area_deformed / area_initial);
}

} // namespace mush::analysis::paper

#include "profiles/grain_strain.hpp"

#include "common/error.hpp"
#include "dic/strain.hpp"

#include <algorithm>
#include <cmath>
#include <map>

namespace mush::analysis {

std::vector<std::array<int, 3>> delaunay(const std::vector<double>& px,
                                         const std::vector<double>& py) {
    const int n = static_cast<int>(px.size());
    if (n < 3)
        return {};
    std::vector<double> x = px, y = py;
    double x0 = *std::min_element(x.begin(), x.end()), x1 = *std::max_element(x.begin(), x.end());
    double y0 = *std::min_element(y.begin(), y.end()), y1 = *std::max_element(y.begin(), y.end());
    const double span = std::max(x1 - x0, y1 - y0) + 1e-30, mx = 0.5 * (x0 + x1),
                 my = 0.5 * (y0 + y1);
    // Super-triangle far outside the points.
    x.push_back(mx - 20 * span);
    y.push_back(my - 10 * span);
    x.push_back(mx + 20 * span);
    y.push_back(my - 10 * span);
    x.push_back(mx);
    y.push_back(my + 20 * span);
    struct Tri {
        int a, b, c;
        double ccx, ccy, r2;
    };
    auto make = [&](int a, int b, int c) {
        // counter-clockwise order
        const double cross = (x[b] - x[a]) * (y[c] - y[a]) - (y[b] - y[a]) * (x[c] - x[a]);
        if (cross < 0)
            std::swap(b, c);
        const double ax = x[a], ay = y[a], bx = x[b], by = y[b], cx = x[c], cy = y[c];
        const double d = 2 * (ax * (by - cy) + bx * (cy - ay) + cx * (ay - by));
        const double a2 = ax * ax + ay * ay, b2 = bx * bx + by * by, c2 = cx * cx + cy * cy;
        const double ux = (a2 * (by - cy) + b2 * (cy - ay) + c2 * (ay - by)) / d;
        const double uy = (a2 * (cx - bx) + b2 * (ax - cx) + c2 * (bx - ax)) / d;
        return Tri{a, b, c, ux, uy, (ax - ux) * (ax - ux) + (ay - uy) * (ay - uy)};
    };
    std::vector<Tri> tris{make(n, n + 1, n + 2)};
    // Insert in a spatially coherent order (sorted along x) for fewer, smaller cavities.
    std::vector<int> order(n);
    for (int i = 0; i < n; ++i)
        order[i] = i;
    std::sort(order.begin(), order.end(), [&](int a, int b) { return x[a] < x[b]; });
    for (int p : order) {
        std::map<std::pair<int, int>, int> edges; // boundary of the cavity: edge -> count
        std::vector<Tri> keep;
        keep.reserve(tris.size() + 2);
        for (const Tri& t : tris) {
            const double dx = x[p] - t.ccx, dy = y[p] - t.ccy;
            if (dx * dx + dy * dy < t.r2) {
                for (auto e : {std::make_pair(t.a, t.b), std::make_pair(t.b, t.c),
                               std::make_pair(t.c, t.a)}) {
                    auto key = e.first < e.second ? e : std::make_pair(e.second, e.first);
                    edges[key]++;
                }
            } else {
                keep.push_back(t);
            }
        }
        for (const auto& [e, count] : edges)
            if (count == 1)
                keep.push_back(make(e.first, e.second, p));
        tris.swap(keep);
    }
    std::vector<std::array<int, 3>> out;
    for (const Tri& t : tris)
        if (t.a < n && t.b < n && t.c < n)
            out.push_back({t.a, t.b, t.c});
    return out;
}

std::vector<TriangleStrain> grain_triangle_strains(const GrainState& ref, const GrainState& cur,
                                                   double max_edge_factor) {
    if (ref.size() != cur.size())
        throw InputError("grain strains: reference has " + std::to_string(ref.size()) +
                         " grains, current " + std::to_string(cur.size()) +
                         "; the same grains in the same order are needed");
    std::vector<TriangleStrain> out;
    for (const auto& t : delaunay(ref.x, ref.y)) {
        bool long_edge = false;
        for (int e = 0; e < 3; ++e) {
            const int i = t[e], j = t[(e + 1) % 3];
            if (std::hypot(ref.x[i] - ref.x[j], ref.y[i] - ref.y[j]) >
                max_edge_factor * (ref.r[i] + ref.r[j]))
                long_edge = true;
        }
        if (long_edge)
            continue;
        Eigen::Matrix2d X, x;
        X << ref.x[t[1]] - ref.x[t[0]], ref.x[t[2]] - ref.x[t[0]], ref.y[t[1]] - ref.y[t[0]],
            ref.y[t[2]] - ref.y[t[0]];
        x << cur.x[t[1]] - cur.x[t[0]], cur.x[t[2]] - cur.x[t[0]], cur.y[t[1]] - cur.y[t[0]],
            cur.y[t[2]] - cur.y[t[0]];
        const double det = X.determinant();
        if (std::fabs(det) < 1e-30)
            continue;
        const Eigen::Matrix2d F = x * X.inverse();
        const Eigen::Matrix2d U = right_stretch(F);
        TriangleStrain s;
        s.grains = t;
        s.cx = (ref.x[t[0]] + ref.x[t[1]] + ref.x[t[2]]) / 3;
        s.cy = (ref.y[t[0]] + ref.y[t[1]] + ref.y[t[2]]) / 3;
        s.area = 0.5 * std::fabs(det);
        s.exx = U(0, 0) - 1;
        s.eyy = U(1, 1) - 1;
        s.exy = U(0, 1);
        s.area_strain = F.determinant() - 1;
        out.push_back(s);
    }
    return out;
}

} // namespace mush::analysis

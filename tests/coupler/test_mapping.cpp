#include "circle_cell_area.hpp"
#include "exchange/node_kind.hpp"
#include "fill.hpp"
#include "mapping.hpp"

#include <catch2/catch.hpp>
#include <cmath>
#include <map>
#include <omp.h>

using namespace mush::coupler;
using namespace mush::exchange;

namespace {

// A DEM state of one wall and one tiny body at (x, y) m, away from what a test looks at.
Message one_wall_state(double x, double y) {
    const std::map<std::string, size_t> dims{
        {"n_bodies", 1}, {"n_circles", 1}, {"n_walls", 1}, {"n_membrane", 0}};
    Message s = filled_message(dem_state(), dims, 3);
    s.put("bodies/position", std::vector<double>{x, y}, {1, 2});
    s.put("circles/body", std::vector<int64_t>{0}, {1});
    s.put("circles/offset", std::vector<double>{0, 0}, {1, 2});
    s.put("circles/radius", std::vector<double>{1e-6}, {1});
    return s;
}

} // namespace

TEST_CASE("circle-rectangle area is exact against fine quadrature and limits") {
    // Whole disc, half disc, quarter disc.
    CHECK(circle_rectangle_area(0, 0, 1, -2, 2, -2, 2) == Approx(M_PI).epsilon(1e-14));
    CHECK(circle_rectangle_area(0, 0, 1, 0, 2, -2, 2) == Approx(M_PI / 2).epsilon(1e-14));
    CHECK(circle_rectangle_area(0, 0, 1, 0, 2, 0, 2) == Approx(M_PI / 4).epsilon(1e-14));
    CHECK(circle_rectangle_area(0, 0, 1, 2, 3, 0, 1) == 0.0);
    // Random cells against a 4000 x 4000 midpoint rule.
    const double cx = 0.37, cy = -0.21, r = 1.3;
    const double cells[][4] = {
        {-1, 0, -1, 0}, {0.5, 1.5, 0.2, 1.2}, {-1.2, -0.2, 0.4, 1.4}, {0.2, 0.4, -0.3, -0.1}};
    for (const auto& c : cells) {
        const int n = 4000;
        double hx = (c[1] - c[0]) / n, hy = (c[3] - c[2]) / n, sum = 0;
        for (int i = 0; i < n; ++i)
            for (int j = 0; j < n; ++j) {
                double x = c[0] + (i + 0.5) * hx - cx, y = c[2] + (j + 0.5) * hy - cy;
                sum += (x * x + y * y <= r * r) ? hx * hy : 0.0;
            }
        CHECK(circle_rectangle_area(cx, cy, r, c[0], c[1], c[2], c[3]) == Approx(sum).margin(2e-5));
    }
}

TEST_CASE("grid areas of a disc equal the per-cell closed form") {
    std::vector<double> xs{-0.31, -0.1, 0.07, 0.2, 0.55, 0.9}, ys{-0.8, -0.45, 0.0, 0.3, 0.61};
    std::vector<double> out;
    circle_grid_areas(0.12, -0.05, 0.6, xs, ys, out);
    double total = 0;
    for (size_t j = 0; j + 1 < ys.size(); ++j)
        for (size_t i = 0; i + 1 < xs.size(); ++i) {
            double want =
                circle_rectangle_area(0.12, -0.05, 0.6, xs[i], xs[i + 1], ys[j], ys[j + 1]);
            CHECK(out[j * (xs.size() - 1) + i] == Approx(want).margin(1e-15));
            total += want;
        }
    CHECK(total > 0.5);
}

TEST_CASE("mapping: solid fraction integrates to the hydrodynamic area; forces are conserved") {
    LatticeGeometry g{40, 30, 1e-4, 0.0, 0.0};
    Mapping map(g, MappingOptions{0.8, false, true});
    std::map<std::string, size_t> dims{
        {"n_bodies", 3}, {"n_circles", 6}, {"n_walls", 0}, {"n_membrane", 0}};
    Message s = filled_message(dem_state(), dims, 3);
    std::vector<double> pos{1.2e-3, 1.1e-3, 2.5e-3, 1.6e-3, 3.1e-3, 0.9e-3};
    s.put("bodies/position", pos, {3, 2});
    s.put("circles/body", std::vector<int64_t>{0, 0, 1, 1, 2, 2}, {6});
    s.put("circles/offset",
          std::vector<double>{-1e-4, 0, 1e-4, 0, 0, -1.2e-4, 0, 1.2e-4, 0.5e-4, 0.5e-4, -0.5e-4,
                              -0.5e-4},
          {6, 2});
    std::vector<double> radius{1.5e-4, 1.5e-4, 1.2e-4, 1.2e-4, 1.0e-4, 1.0e-4};
    s.put("circles/radius", radius, {6});
    Message in(lbm_input());
    map.to_lattice(s, in);
    const auto& eps = in.f64("solid_fraction");
    double area = 0;
    for (double e : eps)
        area += e * g.dx * g.dx;
    // Circles of one clump overlap; clipping at 1 per node removes only part of the lens.
    double sum_circles = 0;
    for (double r : radius)
        sum_circles += M_PI * 0.64 * r * r;
    CHECK(area <= sum_circles * (1 + 1e-12));
    CHECK(area > 0.8 * sum_circles);

    Message out(lbm_output());
    std::vector<double> f(2 * g.nodes());
    double fx = 0, fy = 0;
    for (size_t k = 0; k < g.nodes(); ++k) {
        f[2 * k] = eps[k] > 0 ? std::sin(0.1 * k) : 0.0;
        f[2 * k + 1] = eps[k] > 0 ? std::cos(0.07 * k) : 0.0;
        fx += f[2 * k];
        fy += f[2 * k + 1];
    }
    out.put("hydro_force", f, {g.ny, g.nx, 2});
    out.put("pressure", std::vector<double>(g.nodes()), {g.ny, g.nx});
    Message din(dem_input());
    map.to_bodies(out, din);
    const auto& bf = din.f64("body_force");
    double bx = bf[0] + bf[2] + bf[4], by = bf[1] + bf[3] + bf[5];
    CHECK(bx == Approx(fx).epsilon(1e-12));
    CHECK(by == Approx(fy).epsilon(1e-12));
}

TEST_CASE("rigid-body velocity at nodes is v + omega x r") {
    LatticeGeometry g{20, 20, 1e-4, 0.0, 0.0};
    Mapping map(g, MappingOptions{1.0, false, false});
    std::map<std::string, size_t> dims{
        {"n_bodies", 1}, {"n_circles", 1}, {"n_walls", 0}, {"n_membrane", 0}};
    Message s = filled_message(dem_state(), dims, 1);
    s.put("bodies/position", std::vector<double>{1e-3, 1e-3}, {1, 2});
    s.put("bodies/velocity", std::vector<double>{0.1, -0.2}, {1, 2});
    s.put("bodies/angular_velocity", std::vector<double>{50.0}, {1});
    s.put("circles/body", std::vector<int64_t>{0}, {1});
    s.put("circles/offset", std::vector<double>{0, 0}, {1, 2});
    s.put("circles/radius", std::vector<double>{4e-4}, {1});
    Message in(lbm_input());
    map.to_lattice(s, in);
    const auto& u = in.f64("solid_velocity");
    size_t i = 12, j = 9, k = j * 20 + i; // node at (1.25e-3, 0.95e-3): r = (2.5e-4, -0.5e-4)
    CHECK(u[2 * k] == Approx(0.1 - 50.0 * (-0.5e-4)));
    CHECK(u[2 * k + 1] == Approx(-0.2 + 50.0 * 2.5e-4));
}

TEST_CASE("solid zone: nodes outside the membrane polygon, as point_in_polygon says") {
    LatticeGeometry g{60, 50, 1e-4, -1e-3, -1e-3};
    Mapping map(g, MappingOptions{0.8, true, false});
    const size_t nb = 24;
    std::map<std::string, size_t> dims{
        {"n_bodies", nb}, {"n_circles", nb}, {"n_walls", 0}, {"n_membrane", nb}};
    Message s = filled_message(dem_state(), dims, 5);
    std::vector<double> pos(2 * nb), px, py;
    std::vector<int64_t> chain(nb), cb(nb);
    for (size_t b = 0; b < nb; ++b) { // a star: radius alternating 1.5 and 2.3 mm
        double t = 2 * M_PI * b / nb, r = (b % 2 ? 1.5e-3 : 2.3e-3);
        pos[2 * b] = 2e-3 + r * std::cos(t);
        pos[2 * b + 1] = 1.5e-3 + r * std::sin(t);
        px.push_back(pos[2 * b]);
        py.push_back(pos[2 * b + 1]);
        chain[b] = cb[b] = static_cast<int64_t>(b);
    }
    s.put("bodies/position", pos, {nb, 2});
    s.put("circles/body", cb, {nb});
    s.put("circles/offset", std::vector<double>(2 * nb, 0.0), {nb, 2});
    s.put("circles/radius", std::vector<double>(nb, 5e-5), {nb});
    s.put("membrane/body", chain, {nb});
    Message in(lbm_input());
    map.to_lattice(s, in);
    const auto& kind = in.u8("node_kind");
    size_t mismatches = 0, outside = 0;
    for (size_t j = 0; j < g.ny; ++j)
        for (size_t i = 0; i < g.nx; ++i) {
            bool zone = kind[j * g.nx + i] == static_cast<uint8_t>(NodeKind::SolidZone);
            outside += zone;
            mismatches += zone == point_in_polygon(g.node_x(i), g.node_y(j), px, py);
        }
    CHECK(mismatches == 0);
    CHECK(outside > 0);
    CHECK(outside < g.nodes());
}

TEST_CASE("solid_zone_moves: the zone's rim moves with the nearest membrane body") {
    LatticeGeometry g{60, 50, 1e-4, -1e-3, -1e-3};
    const size_t nb = 24;
    std::map<std::string, size_t> dims{
        {"n_bodies", nb}, {"n_circles", nb}, {"n_walls", 0}, {"n_membrane", nb}};
    Message s = filled_message(dem_state(), dims, 5);
    std::vector<double> pos(2 * nb), vel(2 * nb), px, py;
    std::vector<int64_t> chain(nb), cb(nb);
    for (size_t b = 0; b < nb; ++b) { // the star of the test above, each body its own velocity
        double t = 2 * M_PI * b / nb, r = (b % 2 ? 1.5e-3 : 2.3e-3);
        pos[2 * b] = 2e-3 + r * std::cos(t);
        pos[2 * b + 1] = 1.5e-3 + r * std::sin(t);
        vel[2 * b] = 1e-6 * double(b + 1);
        vel[2 * b + 1] = -2e-6 * double(b + 1);
        px.push_back(pos[2 * b]);
        py.push_back(pos[2 * b + 1]);
        chain[b] = cb[b] = static_cast<int64_t>(b);
    }
    s.put("bodies/position", pos, {nb, 2});
    s.put("bodies/velocity", vel, {nb, 2});
    s.put("bodies/angular_velocity", std::vector<double>(nb, 0.0), {nb});
    s.put("circles/body", cb, {nb});
    s.put("circles/offset", std::vector<double>(2 * nb, 0.0), {nb, 2});
    s.put("circles/radius", std::vector<double>(nb, 5e-5), {nb});
    s.put("membrane/body", chain, {nb});
    const auto kinds = [&](bool moves, std::vector<double>* us) {
        MappingOptions o{0.8, true, false};
        o.solid_zone_moves = moves;
        Mapping map(g, o);
        Message in(lbm_input());
        map.to_lattice(s, in);
        if (us)
            *us = in.f64("solid_velocity");
        return in.u8("node_kind");
    };
    const auto at = [&](const std::vector<uint8_t>& k, long i, long j) {
        return k[static_cast<size_t>(j) * g.nx + static_cast<size_t>(i)];
    };
    const auto liquid = [](uint8_t k) {
        return k == static_cast<uint8_t>(NodeKind::Liquid) ||
               k == static_cast<uint8_t>(NodeKind::PartiallySaturated);
    };
    const auto touches_liquid = [&](const std::vector<uint8_t>& k, long i, long j) {
        for (long dj = -1; dj <= 1; ++dj)
            for (long di = -1; di <= 1; ++di)
                if (i + di >= 0 && j + dj >= 0 && i + di < long(g.nx) && j + dj < long(g.ny) &&
                    liquid(at(k, i + di, j + dj)))
                    return true;
        return false;
    };
    const auto rest = kinds(false, nullptr);
    std::vector<double> us;
    const auto moving = kinds(true, &us);
    size_t rim = 0, deep = 0, wrong = 0;
    double worst = 0;
    for (long j = 0; j < long(g.ny); ++j)
        for (long i = 0; i < long(g.nx); ++i) {
            const uint8_t a = at(rest, i, j), b = at(moving, i, j);
            CHECK(a != static_cast<uint8_t>(NodeKind::MovingWall)); // off: the zone is at rest
            if (a != static_cast<uint8_t>(NodeKind::SolidZone)) {
                wrong += a != b; // inside the membrane nothing changes
                continue;
            }
            if (b == static_cast<uint8_t>(NodeKind::SolidZone)) {
                ++deep;
                wrong += touches_liquid(moving, i, j); // no zone node at rest beside the liquid
                continue;
            }
            ++rim;
            wrong += b != static_cast<uint8_t>(NodeKind::MovingWall) || !touches_liquid(rest, i, j);
            size_t nearest = 0;
            double best = 1e300;
            for (size_t m = 0; m < nb; ++m) {
                const double d2 = std::pow(pos[2 * m] - g.node_x(size_t(i)), 2) +
                                  std::pow(pos[2 * m + 1] - g.node_y(size_t(j)), 2);
                if (d2 < best) {
                    best = d2;
                    nearest = m;
                }
            }
            const size_t n = size_t(j) * g.nx + size_t(i);
            worst = std::max({worst, std::abs(us[2 * n] - vel[2 * nearest]),
                              std::abs(us[2 * n + 1] - vel[2 * nearest + 1])});
        }
    CHECK(wrong == 0);
    CHECK(rim > 100); // the star's perimeter, about 25 mm, at 0.1 mm spacing
    CHECK(deep > rim);
    CHECK(worst == 0.0);

    // A push plate inside the star, moving up: the zone behind it (inside the polygon) stays at
    // rest, and every moving node inside the polygon is the plate's own.
    std::map<std::string, size_t> dims_plate = dims;
    dims_plate["n_walls"] = 1;
    Message sp = filled_message(dem_state(), dims_plate, 5);
    for (const char* name : {"bodies/position", "bodies/velocity", "bodies/angular_velocity",
                             "circles/body", "circles/offset", "circles/radius", "membrane/body"})
        if (s.has(name)) {
            if (std::string(name) == "circles/body" || std::string(name) == "membrane/body")
                sp.put(name, s.i64(name), {nb});
            else
                sp.put(name, s.f64(name),
                       std::string(name) == "bodies/angular_velocity" ||
                               std::string(name) == "circles/radius"
                           ? std::vector<size_t>{nb}
                           : std::vector<size_t>{nb, 2});
        }
    const double plate_v = 3e-5;
    sp.put("walls/endpoints", std::vector<double>{1.5e-3, 0.6e-3, 2.5e-3, 0.6e-3}, {1, 4});
    sp.put("walls/velocity", std::vector<double>{0.0, plate_v}, {1, 2});
    MappingOptions op{0.8, true, true};
    op.solid_zone_moves = true;
    Mapping mp(g, op);
    Message inp(lbm_input());
    mp.to_lattice(sp, inp);
    const auto& kp = inp.u8("node_kind");
    const auto& up = inp.f64("solid_velocity");
    size_t behind = 0, inside_moving_not_plate = 0;
    for (size_t j = 0; j < g.ny; ++j)
        for (size_t i = 0; i < g.nx; ++i) {
            const size_t n = j * g.nx + i;
            if (!point_in_polygon(g.node_x(i), g.node_y(j), px, py))
                continue;
            behind += kp[n] == static_cast<uint8_t>(NodeKind::SolidZone);
            if (kp[n] == static_cast<uint8_t>(NodeKind::MovingWall))
                inside_moving_not_plate += up[2 * n] != 0.0 || up[2 * n + 1] != plate_v;
        }
    CHECK(behind > 0);                   // the plate's wake is there ...
    CHECK(inside_moving_not_plate == 0); // ... and at rest
}

TEST_CASE("a tilted wall is a closed staircase: no D2Q9 link crosses it") {
    // The push plate of shear.plate_tilt: a segment off the lattice axes. Liquid on either side
    // must stay apart: every link between two liquid nodes lies on one side of the segment.
    const LatticeGeometry g{60, 44, 1e-4, 0.0, 0.0};
    Mapping map(g, MappingOptions{0.8, false, true});
    const int cx[8] = {1, 0, -1, 0, 1, -1, -1, 1}, cy[8] = {0, 1, 0, -1, 1, 1, -1, -1};
    for (double tilt : {0.05, 0.12, 0.3, -0.2, 0.7}) {
        Message s = one_wall_state(5.8e-3, 4.2e-3);
        const double x0 = 0.43e-3, y0 = 1.37e-3, L = 5.0e-3;
        const double x1 = x0 + L, y1 = y0 + L * std::tan(tilt) * (tilt > 0.5 ? 0.5 : 1.0);
        s.put("walls/endpoints", std::vector<double>{x0, y0, x1, y1}, {1, 4});
        s.put("walls/velocity", std::vector<double>{0.0, 0.0}, {1, 2}); // fixed: no wake
        Message in(lbm_input());
        map.to_lattice(s, in);
        const auto& kind = in.u8("node_kind");
        const double ex = x1 - x0, ey = y1 - y0;
        const auto side = [&](double x, double y) { return (x - x0) * ey - (y - y0) * ex; };
        size_t crossings = 0, walls = 0, links = 0;
        for (size_t j = 1; j + 1 < g.ny; ++j)
            for (size_t i = 1; i + 1 < g.nx; ++i) {
                const size_t n = j * g.nx + i;
                walls += kind[n] == static_cast<uint8_t>(NodeKind::FixedWall);
                if (kind[n] != static_cast<uint8_t>(NodeKind::Liquid))
                    continue;
                for (int d = 0; d < 8; ++d) {
                    const size_t m = (j + cy[d]) * g.nx + (i + cx[d]);
                    if (kind[m] != static_cast<uint8_t>(NodeKind::Liquid))
                        continue;
                    ++links;
                    const double xa = g.node_x(i), ya = g.node_y(j);
                    const double xb = g.node_x(i + cx[d]), yb = g.node_y(j + cy[d]);
                    const double sa = side(xa, ya), sb = side(xb, yb);
                    if (sa * sb >= 0)
                        continue;
                    // the link crosses the segment's line; inside the segment?
                    const double f = sa / (sa - sb);
                    const double px = xa + f * (xb - xa), py = ya + f * (yb - ya);
                    const double t = ((px - x0) * ex + (py - y0) * ey) / (ex * ex + ey * ey);
                    crossings += t >= 0 && t <= 1;
                }
            }
        INFO("tilt " << tilt << " rad: " << walls << " wall nodes, " << links << " links");
        CHECK(crossings == 0);
        CHECK(walls >= 50); // at least one node per column it spans
    }
}

TEST_CASE("solid zone: vertices on node rows and beyond the lattice, as point_in_polygon says") {
    // The scanline tests each edge only on the rows its y range spans: edges that start or end
    // exactly on a row of nodes, horizontal edges and edges leaving the lattice must not be
    // missed.
    LatticeGeometry g{40, 30, 1e-4, 0.0, 0.0};
    Mapping map(g, MappingOptions{0.8, true, false});
    const size_t nb = 10;
    // y on node rows (j + 1/2) dx, two vertices beyond the top and bottom, one horizontal edge
    const double vx[nb] = {0.2e-3, 1.5e-3, 3.05e-3, 3.8e-3, 4.6e-3,
                           3.3e-3, 2.5e-3, 1.7e-3,  0.9e-3, 0.35e-3};
    const double vy[nb] = {0.25e-3, -0.4e-3, 0.75e-3, 0.75e-3, 1.55e-3,
                           3.6e-3,  2.05e-3, 2.05e-3, 2.85e-3, 1.45e-3};
    std::map<std::string, size_t> dims{
        {"n_bodies", nb}, {"n_circles", nb}, {"n_walls", 0}, {"n_membrane", nb}};
    Message s = filled_message(dem_state(), dims, 5);
    std::vector<double> pos(2 * nb), px(vx, vx + nb), py(vy, vy + nb);
    std::vector<int64_t> chain(nb);
    for (size_t b = 0; b < nb; ++b) {
        pos[2 * b] = vx[b];
        pos[2 * b + 1] = vy[b];
        chain[b] = static_cast<int64_t>(b);
    }
    s.put("bodies/position", pos, {nb, 2});
    s.put("circles/body", chain, {nb});
    s.put("circles/offset", std::vector<double>(2 * nb, 0.0), {nb, 2});
    s.put("circles/radius", std::vector<double>(nb, 1e-6), {nb});
    s.put("membrane/body", chain, {nb});
    Message in(lbm_input());
    map.to_lattice(s, in);
    const auto& kind = in.u8("node_kind");
    size_t mismatches = 0, inside = 0;
    for (size_t j = 0; j < g.ny; ++j)
        for (size_t i = 0; i < g.nx; ++i) {
            const bool zone = kind[j * g.nx + i] == static_cast<uint8_t>(NodeKind::SolidZone);
            const bool in_polygon = point_in_polygon(g.node_x(i), g.node_y(j), px, py);
            inside += in_polygon;
            mismatches += zone == in_polygon;
        }
    CHECK(mismatches == 0);
    CHECK(inside > 100);
}

TEST_CASE("the wake behind a moving wall is every node behind it within its ends' reach") {
    // The nodes the push plate has swept become solid zone: behind its face by more than half a
    // spacing, where the line through the node along the wall's velocity meets the wall within
    // half a spacing of its ends. Checked node by node against that definition, for walls along
    // and off the axes, moving along their normal and at an angle to it (a tilted push plate
    // moving straight up: there the swept zone's sides are along the motion, and a zone cut
    // along the normal left liquid under the plate's lower end, which ran away).
    const LatticeGeometry g{50, 40, 1e-4, -0.2e-3, 0.1e-3};
    Mapping map(g, MappingOptions{0.8, false, true});
    for (double angle : {0.0, 0.2, -0.35, 1.2, M_PI / 2, 2.5, M_PI})
        for (double off_normal : {0.0, 0.18, -0.4}) {
            Message s = one_wall_state(4.0e-3, 3.5e-3);
            const double L = 2.2e-3, x0 = 1.6e-3, y0 = 1.9e-3;
            const double ex = L * std::cos(angle), ey = L * std::sin(angle);
            const double nx = -ey / L, ny = ex / L, speed = 3e-5;
            // The velocity's direction: the normal turned towards the wall by off_normal.
            const double ux = std::cos(off_normal) * nx + std::sin(off_normal) * ex / L,
                         uy = std::cos(off_normal) * ny + std::sin(off_normal) * ey / L;
            s.put("walls/endpoints", std::vector<double>{x0, y0, x0 + ex, y0 + ey}, {1, 4});
            s.put("walls/velocity", std::vector<double>{speed * ux, speed * uy}, {1, 2});
            Message in(lbm_input());
            map.to_lattice(s, in);
            const auto& kind = in.u8("node_kind");
            size_t mismatches = 0, wake = 0, off_the_normal_cut = 0;
            const double margin = 0.5 * g.dx / L;
            for (size_t j = 0; j < g.ny; ++j)
                for (size_t i = 0; i < g.nx; ++i) {
                    const uint8_t k = kind[j * g.nx + i];
                    if (k == static_cast<uint8_t>(NodeKind::MovingWall))
                        continue; // the wall's own band, drawn over its wake
                    const double rx = g.node_x(i) - x0, ry = g.node_y(j) - y0;
                    const double depth = rx * nx + ry * ny;
                    // Where the line through the node along the velocity meets the wall's line.
                    const double along = -depth / (ux * nx + uy * ny);
                    const double t = ((rx + along * ux) * ex + (ry + along * uy) * ey) / (L * L);
                    const bool behind = t >= -margin && t <= 1 + margin && depth <= -0.5 * g.dx;
                    const double t_normal = (rx * ex + ry * ey) / (L * L);
                    off_the_normal_cut +=
                        behind !=
                        (t_normal >= -margin && t_normal <= 1 + margin && depth <= -0.5 * g.dx);
                    wake += behind;
                    mismatches += behind != (k == static_cast<uint8_t>(NodeKind::SolidZone));
                }
            INFO("wall at " << angle << " rad moving " << off_normal
                            << " rad off its normal: " << wake << " wake nodes, "
                            << off_the_normal_cut << " of them (or not) only along the motion");
            CHECK(mismatches == 0);
            CHECK(wake > 50);
            if (off_normal != 0.0)
                CHECK(off_the_normal_cut > 10); // the old cut along the normal fails here
        }
}

TEST_CASE("mapping a paper-size state gives bitwise the same answer on 1 and 2 threads") {
    // 3000 two-circle clumps (6000 circles, above the threshold where the mapping goes
    // parallel) scattered over a 200 x 150 lattice, with velocities and spins.
    LatticeGeometry g{200, 150, 4e-5, 0.0, 0.0};
    const size_t nb = 3000, nc = 2 * nb;
    std::map<std::string, size_t> dims{
        {"n_bodies", nb}, {"n_circles", nc}, {"n_walls", 0}, {"n_membrane", 0}};
    Message s = filled_message(dem_state(), dims, 7);
    std::vector<double> pos(2 * nb), ang(nb), vel(2 * nb), omg(nb), off(2 * nc), rad(nc);
    std::vector<int64_t> body(nc);
    for (size_t b = 0; b < nb; ++b) {
        const double u = std::fmod(0.618034 * double(b), 1.0), v = std::fmod(0.414214 * b, 1.0);
        pos[2 * b] = 2e-4 + u * 7.6e-3;
        pos[2 * b + 1] = 2e-4 + v * 5.6e-3;
        ang[b] = 6.283 * std::fmod(0.7548 * b, 1.0);
        vel[2 * b] = 1e-5 * std::sin(0.3 * b);
        vel[2 * b + 1] = 1e-5 * std::cos(0.2 * b);
        omg[b] = 0.1 * std::sin(0.11 * b);
        for (int k = 0; k < 2; ++k) {
            const size_t c = 2 * b + k;
            body[c] = static_cast<int64_t>(b);
            off[2 * c] = (k == 0 ? -1.0 : 1.0) * 2e-5;
            off[2 * c + 1] = 0.0;
            rad[c] = 4e-5 + 1e-5 * std::fmod(0.3819 * c, 1.0);
        }
    }
    s.put("bodies/position", pos, {nb, 2});
    s.put("bodies/angle", ang, {nb});
    s.put("bodies/velocity", vel, {nb, 2});
    s.put("bodies/angular_velocity", omg, {nb});
    s.put("circles/body", body, {nc});
    s.put("circles/offset", off, {nc, 2});
    s.put("circles/radius", rad, {nc});
    std::vector<double> f(2 * g.nodes());
    for (size_t k = 0; k < f.size(); ++k)
        f[k] = 1e-9 * std::sin(0.013 * double(k));
    Message out(lbm_output());
    out.put("hydro_force", f, {g.ny, g.nx, 2});
    out.put("pressure", std::vector<double>(g.nodes()), {g.ny, g.nx});

    auto map_with = [&](int threads, Message& in, Message& din) {
        omp_set_num_threads(threads);
        Mapping map(g, MappingOptions{0.8, false, true});
        map.to_lattice(s, in);
        map.to_bodies(out, din);
    };
    Message in1(lbm_input()), in2(lbm_input()), din1(dem_input()), din2(dem_input());
    map_with(1, in1, din1);
    map_with(2, in2, din2);
    CHECK(in1.f64("solid_fraction") == in2.f64("solid_fraction"));
    CHECK(in1.f64("solid_velocity") == in2.f64("solid_velocity"));
    CHECK(in1.u8("node_kind") == in2.u8("node_kind"));
    CHECK(din1.f64("body_force") == din2.f64("body_force"));
    CHECK(din1.f64("body_torque") == din2.f64("body_torque"));
    double solid = 0;
    for (double e : in1.f64("solid_fraction"))
        solid += e;
    CHECK(solid > 1000); // the clumps did land on the lattice
}

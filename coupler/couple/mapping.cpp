#include "mapping.hpp"

#include "circle_cell_area.hpp"
#include "common/index_loops.hpp"
#include "exchange/node_kind.hpp"

#include <algorithm>
#include <cmath>
#ifdef _OPENMP
#include <omp.h>
#endif

namespace mush::coupler {

namespace {
constexpr size_t kParallelCircles = 4096; // circles mapped per step before threads help
constexpr size_t kParallelNodes = 50000; // lattice nodes scanned for the solid zone

// Whether the segment (x0, y0) + t (ex, ey), t in [0, 1], meets the square of half side h
// centred at (cx, cy) (Liang-Barsky clipping of the parameter interval).
bool segment_crosses_cell(double x0, double y0, double ex, double ey, double cx, double cy,
                          double h) {
    double lo = 0.0, hi = 1.0;
    const auto clip = [&](double p0, double e, double c) {
        if (e == 0.0)
            return std::abs(p0 - c) <= h;
        double t1 = (c - h - p0) / e, t2 = (c + h - p0) / e;
        if (t1 > t2)
            std::swap(t1, t2);
        lo = std::max(lo, t1);
        hi = std::min(hi, t2);
        return lo <= hi;
    };
    return clip(x0, ex, cx) && clip(y0, ey, cy);
}
} // namespace

using exchange::NodeKind;

Mapping::Mapping(LatticeGeometry g, MappingOptions o) : g_(g), o_(o) {
    // The same values node_x / node_y give, looked up in the loops over cells.
    node_x_.resize(g_.nx);
    node_y_.resize(g_.ny);
    for (size_t i = 0; i < g_.nx; ++i)
        node_x_[i] = g_.node_x(i);
    for (size_t j = 0; j < g_.ny; ++j)
        node_y_[j] = g_.node_y(j);
    // The lines between cells, one past the last node too (a box's last edge may lie there).
    edge_x_.resize(g_.nx + 1);
    edge_y_.resize(g_.ny + 1);
    for (size_t i = 0; i <= g_.nx; ++i)
        edge_x_[i] = g_.node_x(i) - 0.5 * g_.dx;
    for (size_t j = 0; j <= g_.ny; ++j)
        edge_y_[j] = g_.node_y(j) - 0.5 * g_.dx;
}

bool point_in_polygon(double x, double y, const std::vector<double>& px,
                      const std::vector<double>& py) {
    bool inside = false;
    size_t n = px.size();
    for (size_t i = 0, j = n - 1; i < n; j = i++) {
        if ((py[i] > y) != (py[j] > y) &&
            x < (px[j] - px[i]) * (y - py[i]) / (py[j] - py[i]) + px[i])
            inside = !inside;
    }
    return inside;
}

void Mapping::to_lattice(const exchange::Message& s, exchange::Message& out) {
    const auto& pos = s.f64("bodies/position");
    const auto& ang = s.f64("bodies/angle");
    const auto& vel = s.f64("bodies/velocity");
    const auto& omg = s.f64("bodies/angular_velocity");
    const auto& cbody = s.i64("circles/body");
    const auto& coff = s.f64("circles/offset");
    const auto& crad = s.f64("circles/radius");
    n_bodies_ = s.dim("n_bodies");
    size_t nn = g_.nodes();
    const double dx = g_.dx, cell = dx * dx;
    const size_t nc = cbody.size();
    // Checked before the passes below, so that they have no error path (some run in a team).
    for (size_t c = 0; c < nc; ++c)
        if (static_cast<size_t>(cbody[c]) >= n_bodies_)
            throw exchange::SchemaError("dem_state: circle " + std::to_string(c) + " names body " +
                                        std::to_string(cbody[c]) + " of " +
                                        std::to_string(n_bodies_));

    body_x_.resize(n_bodies_);
    body_y_.resize(n_bodies_);
    body_cos_.resize(n_bodies_);
    body_sin_.resize(n_bodies_);
    boxes_.resize(nc);
    first_.resize(nc + 1);
    first_[0] = 0;
    // The message's arrays of the previous step are taken back (no allocation, no fresh pages
    // per step); every element is written below, row band by row band.
    auto reuse_f64 = [&](const char* name, size_t n) {
        std::vector<double> v;
        if (out.has(name))
            v = std::move(out.f64_mut(name));
        v.resize(n);
        return v;
    };
    std::vector<double> frac = reuse_f64("solid_fraction", nn),
                        usol = reuse_f64("solid_velocity", 2 * nn);
    std::vector<uint8_t> kind;
    if (out.has("node_kind"))
        kind = std::move(out.u8_mut("node_kind"));
    kind.resize(nn);
    node_area_.resize(nn);

    const auto body_pass = [&](size_t b) {
        body_x_[b] = pos[2 * b];
        body_y_[b] = pos[2 * b + 1];
        body_cos_[b] = std::cos(ang[b]);
        body_sin_[b] = std::sin(ang[b]);
    };
    // Each circle's candidate cells (its bounding box) get fixed slots in area_, filled in
    // parallel; the sums below run over circles in order, so they do not depend on the threads.
    const auto box_pass = [&](size_t c) {
        const auto b = static_cast<size_t>(cbody[c]);
        const double ca = body_cos_[b], sa = body_sin_[b];
        Box& bx = boxes_[c];
        bx.cx = pos[2 * b] + ca * coff[2 * c] - sa * coff[2 * c + 1];
        bx.cy = pos[2 * b + 1] + sa * coff[2 * c] + ca * coff[2 * c + 1];
        bx.r = crad[c] * o_.hydrodynamic_radius;
        bx.body = static_cast<uint32_t>(b);
        bx.i0 = std::max(0L, static_cast<long>(std::floor((bx.cx - bx.r - g_.origin_x) / dx)));
        bx.j0 = std::max(0L, static_cast<long>(std::floor((bx.cy - bx.r - g_.origin_y) / dx)));
        bx.i1 = std::min(static_cast<long>(g_.nx) - 1,
                         static_cast<long>(std::floor((bx.cx + bx.r - g_.origin_x) / dx)));
        bx.j1 = std::min(static_cast<long>(g_.ny) - 1,
                         static_cast<long>(std::floor((bx.cy + bx.r - g_.origin_y) / dx)));
        first_[c + 1] = (bx.i1 >= bx.i0 && bx.j1 >= bx.j0)
                            ? static_cast<size_t>((bx.i1 - bx.i0 + 1) * (bx.j1 - bx.j0 + 1))
                            : 0;
    };
    const auto place_slots = [&] {
        for (size_t c = 0; c < nc; ++c)
            first_[c + 1] += first_[c];
        area_.resize(first_[nc]); // kept between steps: no fresh pages to fault in
    };
    const auto circle_areas = [&](size_t c, GridAreaScratch& sc) {
        const Box& bx = boxes_[c];
        if (bx.i1 < bx.i0 || bx.j1 < bx.j0)
            return;
        const auto i0 = static_cast<size_t>(bx.i0), j0 = static_cast<size_t>(bx.j0);
        circle_grid_areas(
            bx.cx, bx.cy, bx.r,
            std::span<const double>(edge_x_).subspan(i0, static_cast<size_t>(bx.i1 - bx.i0) + 2),
            std::span<const double>(edge_y_).subspan(j0, static_cast<size_t>(bx.j1 - bx.j0) + 2),
            area_.data() + first_[c], sc);
    };
    // Sums per node over the circles covering it, in circle order. Threads take bands of rows
    // and each visits every circle's rows inside its band: a node's sum has the same terms in
    // the same order whatever the thread count. A band is cleared just before its sums, by the
    // thread that sums it, and finished by it (while it is in that core's cache).
    const auto clear_band = [&](long band_lo, long band_hi) {
        const auto n0 = static_cast<size_t>(band_lo) * g_.nx,
                   n1 = static_cast<size_t>(band_hi) * g_.nx;
        std::fill(node_area_.begin() + static_cast<std::ptrdiff_t>(n0),
                  node_area_.begin() + static_cast<std::ptrdiff_t>(n1), 0.0);
        std::fill(frac.begin() + static_cast<std::ptrdiff_t>(n0),
                  frac.begin() + static_cast<std::ptrdiff_t>(n1), 0.0);
        std::fill(usol.begin() + static_cast<std::ptrdiff_t>(2 * n0),
                  usol.begin() + static_cast<std::ptrdiff_t>(2 * n1), 0.0);
        std::fill(kind.begin() + static_cast<std::ptrdiff_t>(n0),
                  kind.begin() + static_cast<std::ptrdiff_t>(n1),
                  static_cast<uint8_t>(NodeKind::Liquid));
    };
    const auto add_band = [&](long band_lo, long band_hi) {
        for (size_t c = 0; c < nc; ++c) {
            const Box& bx = boxes_[c];
            const long j_lo = std::max(bx.j0, band_lo), j_hi = std::min(bx.j1, band_hi - 1);
            if (j_lo > j_hi || bx.i1 < bx.i0)
                continue;
            const size_t b = bx.body;
            const double vx = vel[2 * b], vy = vel[2 * b + 1], w = omg[b];
            const long width = bx.i1 - bx.i0 + 1;
            for (long j = j_lo; j <= j_hi; ++j) {
                const double* a = area_.data() + first_[c] + (j - bx.j0) * width;
                const double ry = node_y_[static_cast<size_t>(j)] - body_y_[b];
                const size_t row = static_cast<size_t>(j) * g_.nx;
                for (long i = bx.i0; i <= bx.i1; ++i, ++a) {
                    if (*a <= 0)
                        continue;
                    const size_t n = row + static_cast<size_t>(i);
                    const double rx = node_x_[static_cast<size_t>(i)] - body_x_[b];
                    node_area_[n] += *a;
                    // rigid-body velocity at the node: v + omega x r
                    usol[2 * n] += *a * (vx - w * ry);
                    usol[2 * n + 1] += *a * (vy + w * rx);
                }
            }
        }
    };
    const auto finish_band = [&](long band_lo, long band_hi) {
        for (size_t n = static_cast<size_t>(band_lo) * g_.nx,
                    end = static_cast<size_t>(band_hi) * g_.nx;
             n < end; ++n)
            if (node_area_[n] > 0) {
                usol[2 * n] /= node_area_[n];
                usol[2 * n + 1] /= node_area_[n];
                frac[n] = std::min(1.0, node_area_[n] / cell);
                kind[n] = static_cast<uint8_t>(NodeKind::PartiallySaturated);
            }
    };
    const auto band = [&](long lo, long hi) {
        clear_band(lo, hi);
        add_band(lo, hi);
        finish_band(lo, hi);
    };
    // Threads only pay off for large states: on a small one (the demo, a few hundred grains)
    // the team's fork and barrier cost more than the work, and far more when the two cores are
    // also running the solvers. One team does every pass: a fork per pass costs its wake-ups.
    if (fork_team(nc > kParallelCircles)) {
#pragma omp parallel
        {
#pragma omp for schedule(static)
            for (size_t b = 0; b < n_bodies_; ++b)
                body_pass(b);
#pragma omp for schedule(static)
            for (size_t c = 0; c < nc; ++c)
                box_pass(c);
#pragma omp single
            place_slots();
            GridAreaScratch sc;
#pragma omp for schedule(static)
            for (size_t c = 0; c < nc; ++c)
                circle_areas(c, sc);
            long band_lo = 0, band_hi = static_cast<long>(g_.ny);
#ifdef _OPENMP
            const long threads = omp_get_num_threads(), me = omp_get_thread_num();
            band_lo = static_cast<long>(g_.ny) * me / threads;
            band_hi = static_cast<long>(g_.ny) * (me + 1) / threads;
#endif
            band(band_lo, band_hi);
        }
    } else {
        for (size_t b = 0; b < n_bodies_; ++b)
            body_pass(b);
        for (size_t c = 0; c < nc; ++c)
            box_pass(c);
        place_slots();
        GridAreaScratch sc;
        for (size_t c = 0; c < nc; ++c)
            circle_areas(c, sc);
        band(0, static_cast<long>(g_.ny));
    }

    // Solid zone: nodes outside the polygon through the membrane bodies' centroids.
    const auto& mem = s.i64("membrane/body");
    if (o_.solid_zone_outside_membrane && mem.size() >= 3) {
        std::vector<double> px, py;
        for (auto b : mem) {
            px.push_back(pos[2 * static_cast<size_t>(b)]);
            py.push_back(pos[2 * static_cast<size_t>(b) + 1]);
        }
        // Scanline: per row the polygon's crossings, sorted; a node is inside when an odd
        // number of crossings lie to its right (the even-odd rule of point_in_polygon).
        // Each edge is tested only on the rows its y range spans (one row of slack each way;
        // the test itself is point_in_polygon's), not on every row.
        const size_t nv = px.size();
        const long ny_l = static_cast<long>(g_.ny);
        edge_rows_.assign(g_.ny + 1, 0);
        const auto row_span = [&](size_t v, size_t w, long& lo, long& hi) {
            const double y_lo = std::min(py[v], py[w]), y_hi = std::max(py[v], py[w]);
            // clamped as doubles first: a vertex far off the lattice stays a valid row index
            const double rows = static_cast<double>(g_.ny);
            lo = std::max(0L, static_cast<long>(std::clamp(
                                  std::floor((y_lo - g_.origin_y) / dx - 0.5) - 1, -1.0, rows)));
            hi = std::min(ny_l - 1,
                          static_cast<long>(std::clamp(
                              std::ceil((y_hi - g_.origin_y) / dx - 0.5) + 1, -1.0, rows)));
        };
        for (size_t v = 0, w = nv - 1; v < nv; w = v++) {
            long lo, hi;
            row_span(v, w, lo, hi);
            for (long j = lo; j <= hi; ++j)
                ++edge_rows_[static_cast<size_t>(j) + 1];
        }
        for (size_t j = 0; j < g_.ny; ++j)
            edge_rows_[j + 1] += edge_rows_[j];
        row_edges_.resize(edge_rows_[g_.ny]);
        {
            std::vector<size_t> fill(edge_rows_.begin(), edge_rows_.end() - 1);
            for (size_t v = 0, w = nv - 1; v < nv; w = v++) {
                long lo, hi;
                row_span(v, w, lo, hi);
                for (long j = lo; j <= hi; ++j)
                    row_edges_[fill[static_cast<size_t>(j)]++] = static_cast<uint32_t>(v);
            }
        }
        // One list of crossings per thread, kept over its rows.
        const auto scan_row = [&](size_t j, std::vector<double>& cross) {
            const double y = node_y_[j];
            cross.clear();
            for (size_t e = edge_rows_[j]; e < edge_rows_[j + 1]; ++e) {
                const size_t v = row_edges_[e], w = v == 0 ? nv - 1 : v - 1;
                if ((py[v] > y) != (py[w] > y))
                    cross.push_back((px[w] - px[v]) * (y - py[v]) / (py[w] - py[v]) + px[v]);
            }
            std::sort(cross.begin(), cross.end());
            size_t right = 0; // crossings at or left of the node
            for (size_t i = 0; i < g_.nx; ++i) {
                const double x = node_x_[i];
                while (right < cross.size() && cross[right] <= x)
                    ++right;
                if ((cross.size() - right) % 2 == 0)
                    kind[j * g_.nx + i] = static_cast<uint8_t>(NodeKind::SolidZone);
            }
        };
        if (fork_team(nn > kParallelNodes)) {
#pragma omp parallel
            {
                std::vector<double> cross;
#pragma omp for schedule(static)
                for (size_t j = 0; j < g_.ny; ++j)
                    scan_row(j, cross);
            }
        } else {
            std::vector<double> cross;
            for (size_t j = 0; j < g_.ny; ++j)
                scan_row(j, cross);
        }
    }
    // The zone the membrane makes, before the walls add theirs: only its rim moves.
    std::vector<uint8_t> outside_membrane;
    if (o_.solid_zone_moves)
        outside_membrane = kind;
    // Walls: nodes within half a spacing of a wall segment become (moving) bounce-back nodes.
    const auto& wend = s.f64("walls/endpoints");
    const auto& wvel = s.f64("walls/velocity");
    size_t nw = s.dim("n_walls");
    // Behind a wall that moves across itself (the push plate entering from below) lies the
    // space it came from, outside the sample: solid zone. Left liquid, the nodes just behind
    // the plate's end had their mass pulled out through the receding wall's bounce-back every
    // step faster than the pocket beside them could refill it (paper case D at scale 1 ran away
    // to 0.5 rho0 at the plate's corner after 2.3 d).
    if (o_.walls_as_nodes)
        for (size_t w = 0; w < nw; ++w) {
            const double x0 = wend[4 * w], y0 = wend[4 * w + 1], ex = wend[4 * w + 2] - x0,
                         ey = wend[4 * w + 3] - y0;
            const double vx = wvel[2 * w], vy = wvel[2 * w + 1];
            const double len = std::hypot(ex, ey), speed = std::hypot(vx, vy);
            if (!(len > 0) || !(speed > 0))
                continue;
            double nx_ = -ey / len, ny_ = ex / len; // unit normal, turned to face the motion
            if (nx_ * vx + ny_ * vy < 0) {
                nx_ = -nx_;
                ny_ = -ny_;
            }
            if (nx_ * vx + ny_ * vy < 0.5 * speed)
                continue; // mostly sliding along itself: nothing behind it is left empty
            const double margin = 0.5 * dx / len; // the wall band's reach past its ends
            // What the wall has swept lies behind it along its motion, not along its normal: a
            // node behind it is in the zone when the line through it along the velocity meets
            // the segment (t in [0, 1] plus the margin). For a plate tilted against its motion
            // (0.1 rad) the normal's line through the lower end left the node under the end
            // liquid, its mass drawn out through the receding end's bounce-back until it ran
            // away (0.5 rho0 at 4.4 d). t = (r + s v) . e / len^2 with s = -(r . n) / (v . n),
            // = r . (e - a n) / len^2 with a = (v . e) / (v . n): a is 0 for a wall moving
            // along its normal, where the two lines are one (and the numbers are those of r . e).
            const double a = (vx * ex + vy * ey) / (nx_ * vx + ny_ * vy);
            const double sx = ex - a * nx_, sy = ey - a * ny_;
            for_each_index(static_cast<int64_t>(g_.ny), nn > kParallelNodes, [&](int64_t row) {
                const auto j = static_cast<size_t>(row);
                // On a row both conditions below are linear in x: the nodes that can meet them
                // lie in one x interval; a node of slack each side, then the exact test.
                const double ryj = node_y_[j] - y0;
                double x_lo = -1e300, x_hi = 1e300;
                const auto keep = [&](double slope, double at0, double lo, double hi) {
                    // lo <= slope * rx + at0 <= hi
                    if (slope > 0) {
                        x_lo = std::max(x_lo, (lo - at0) / slope);
                        x_hi = std::min(x_hi, (hi - at0) / slope);
                    } else if (slope < 0) {
                        x_lo = std::max(x_lo, (hi - at0) / slope);
                        x_hi = std::min(x_hi, (lo - at0) / slope);
                    } else if (at0 < lo || at0 > hi) {
                        x_hi = -1e300;
                    }
                };
                keep(sx / (len * len), ryj * sy / (len * len), -margin, 1 + margin);
                keep(nx_, ryj * ny_, -1e300, -0.5 * dx);
                if (!(x_lo <= x_hi))
                    return;
                const double f_lo = std::max(-1.0, (x0 + x_lo - g_.origin_x) / dx - 0.5 - 1),
                             f_hi = std::min(static_cast<double>(g_.nx),
                                             (x0 + x_hi - g_.origin_x) / dx - 0.5 + 1);
                if (!(f_lo <= f_hi) || f_hi < 0)
                    return;
                const size_t i_lo = static_cast<size_t>(std::max(0.0, std::floor(f_lo)));
                const size_t i_hi = std::min(g_.nx, static_cast<size_t>(std::ceil(f_hi)) + 1);
                for (size_t i = i_lo; i < i_hi; ++i) {
                    const double rx = node_x_[i] - x0, ry = node_y_[j] - y0;
                    const double t = (rx * sx + ry * sy) / (len * len);
                    if (t < -margin || t > 1 + margin || rx * nx_ + ry * ny_ > -0.5 * dx)
                        continue;
                    const size_t n = j * g_.nx + i;
                    if (kind[n] == static_cast<uint8_t>(NodeKind::Liquid) ||
                        kind[n] == static_cast<uint8_t>(NodeKind::PartiallySaturated)) {
                        kind[n] = static_cast<uint8_t>(NodeKind::SolidZone);
                        frac[n] = 0.0;
                        usol[2 * n] = usol[2 * n + 1] = 0.0;
                    }
                }
            });
        }
    if (o_.walls_as_nodes)
        for (size_t w = 0; w < nw; ++w) {
            double x0 = wend[4 * w], y0 = wend[4 * w + 1], x1 = wend[4 * w + 2],
                   y1 = wend[4 * w + 3];
            double vx = wvel[2 * w], vy = wvel[2 * w + 1];
            bool moving = vx != 0.0 || vy != 0.0;
            double ex = x1 - x0, ey = y1 - y0, len2 = ex * ex + ey * ey;
            // Along a lattice axis the half-spacing band is a closed row of nodes. A tilted
            // segment's band has steps where one node in a column is the only wall node and a
            // diagonal population passes between the columns' liquid nodes on either side:
            // there every node whose cell the segment crosses is a wall node too (a 4-connected
            // staircase, which no D2Q9 link crosses).
            const bool oblique = ex != 0.0 && ey != 0.0;
            long i0 = std::max(
                0L, static_cast<long>(std::floor((std::min(x0, x1) - g_.origin_x) / dx)) - 1);
            long i1 =
                std::min(static_cast<long>(g_.nx) - 1,
                         static_cast<long>(std::ceil((std::max(x0, x1) - g_.origin_x) / dx)) + 1);
            long j0 = std::max(
                0L, static_cast<long>(std::floor((std::min(y0, y1) - g_.origin_y) / dx)) - 1);
            long j1 =
                std::min(static_cast<long>(g_.ny) - 1,
                         static_cast<long>(std::ceil((std::max(y0, y1) - g_.origin_y) / dx)) + 1);
            for (long j = j0; j <= j1; ++j)
                for (long i = i0; i <= i1; ++i) {
                    double x = g_.node_x(static_cast<size_t>(i)),
                           y = g_.node_y(static_cast<size_t>(j));
                    double t = len2 > 0
                                   ? std::clamp(((x - x0) * ex + (y - y0) * ey) / len2, 0.0, 1.0)
                                   : 0.0;
                    double qx = x0 + t * ex - x, qy = y0 + t * ey - y;
                    if (qx * qx + qy * qy <= 0.25 * dx * dx ||
                        (oblique && segment_crosses_cell(x0, y0, ex, ey, x, y, 0.5 * dx))) {
                        size_t n = static_cast<size_t>(j) * g_.nx + static_cast<size_t>(i);
                        kind[n] = static_cast<uint8_t>(moving ? NodeKind::MovingWall
                                                              : NodeKind::FixedWall);
                        usol[2 * n] = vx;
                        usol[2 * n + 1] = vy;
                        frac[n] = 0.0;
                    }
                }
        }
    if (o_.solid_zone_moves && o_.solid_zone_outside_membrane && mem.size() >= 3)
        move_solid_zone_rim(mem, pos, vel, outside_membrane, kind, usol);
    kind_ = kind;
    out.step = s.step;
    out.time_s = s.time_s;
    out.put("solid_fraction", std::move(frac), {g_.ny, g_.nx});
    out.put("solid_velocity", std::move(usol), {g_.ny, g_.nx, 2});
    out.put("node_kind", std::move(kind), {g_.ny, g_.nx});
}

void Mapping::move_solid_zone_rim(const std::vector<int64_t>& membrane,
                                  const std::vector<double>& pos, const std::vector<double>& vel,
                                  const std::vector<uint8_t>& outside_membrane,
                                  std::vector<uint8_t>& kind, std::vector<double>& usol) const {
    // Membrane centroids in buckets of side h: a rim node lies within about a lattice spacing of
    // the polygon, so within half its longest edge plus that of a vertex; the 3 x 3 buckets
    // around the node's hold every vertex that near.
    const size_t nm = membrane.size();
    double xmin = 1e300, ymin = 1e300, xmax = -1e300, ymax = -1e300, edge = 0;
    for (size_t v = 0; v < nm; ++v) {
        const auto b = static_cast<size_t>(membrane[v]),
                   c = static_cast<size_t>(membrane[(v + 1) % nm]);
        xmin = std::min(xmin, pos[2 * b]);
        xmax = std::max(xmax, pos[2 * b]);
        ymin = std::min(ymin, pos[2 * b + 1]);
        ymax = std::max(ymax, pos[2 * b + 1]);
        edge = std::max(edge, std::hypot(pos[2 * c] - pos[2 * b], pos[2 * c + 1] - pos[2 * b + 1]));
    }
    const double h = 0.5 * edge + 3.0 * g_.dx;
    const long bx = static_cast<long>((xmax - xmin) / h) + 1,
               by = static_cast<long>((ymax - ymin) / h) + 1;
    std::vector<std::vector<uint32_t>> bucket(static_cast<size_t>(bx * by));
    const auto cell_of = [&](double x, double y, long& cx, long& cy) {
        cx = static_cast<long>(std::floor((x - xmin) / h));
        cy = static_cast<long>(std::floor((y - ymin) / h));
    };
    for (size_t v = 0; v < nm; ++v) {
        long cx, cy;
        const auto b = static_cast<size_t>(membrane[v]);
        cell_of(pos[2 * b], pos[2 * b + 1], cx, cy);
        bucket[static_cast<size_t>(cy * bx + cx)].push_back(static_cast<uint32_t>(b));
    }
    const long nx = static_cast<long>(g_.nx), ny = static_cast<long>(g_.ny);
    // Decided on the kinds before any rim node is marked: a rim node is one the liquid touches.
    std::vector<uint32_t> rim;
    for (long j = 0; j < ny; ++j)
        for (long i = 0; i < nx; ++i) {
            const auto n = static_cast<size_t>(j * nx + i);
            // The zone behind a receding wall (the push plate's) stays at rest: moving, its
            // bounce-back would draw the liquid out again (to_lattice, the walls).
            if (kind[n] != static_cast<uint8_t>(NodeKind::SolidZone) ||
                outside_membrane[n] != static_cast<uint8_t>(NodeKind::SolidZone))
                continue;
            bool touches = false;
            for (long dj = -1; dj <= 1 && !touches; ++dj)
                for (long di = -1; di <= 1 && !touches; ++di) {
                    const long ii = i + di, jj = j + dj;
                    touches = ii >= 0 && jj >= 0 && ii < nx && jj < ny &&
                              exchange::carries_liquid(kind[static_cast<size_t>(jj * nx + ii)]);
                }
            if (touches)
                rim.push_back(static_cast<uint32_t>(j * nx + i));
        }
    for (const uint32_t n : rim) {
        const double x = g_.node_x(n % g_.nx), y = g_.node_y(n / g_.nx);
        long cx, cy;
        cell_of(x, y, cx, cy);
        double best = 1e300;
        long nearest = -1;
        for (long qy = std::max(0L, cy - 1); qy <= std::min(by - 1, cy + 1); ++qy)
            for (long qx = std::max(0L, cx - 1); qx <= std::min(bx - 1, cx + 1); ++qx)
                for (const uint32_t b : bucket[static_cast<size_t>(qy * bx + qx)]) {
                    const double d2 = (pos[2 * b] - x) * (pos[2 * b] - x) +
                                      (pos[2 * b + 1] - y) * (pos[2 * b + 1] - y);
                    if (d2 < best) {
                        best = d2;
                        nearest = b;
                    }
                }
        // Only a vertex nearer than h is surely the nearest (every vertex within h of the node
        // lies in the 3 x 3 buckets); a rim node farther from the membrane than that (a wall's
        // corner) stays at rest.
        if (nearest < 0 || best > h * h)
            continue;
        kind[n] = static_cast<uint8_t>(NodeKind::MovingWall);
        usol[2 * n] = vel[2 * static_cast<size_t>(nearest)];
        usol[2 * n + 1] = vel[2 * static_cast<size_t>(nearest) + 1];
    }
}

void Mapping::to_bodies(const exchange::Message& lbm_output, exchange::Message& dem_input) {
    const auto& f = lbm_output.f64("hydro_force");
    if (f.size() != 2 * g_.nodes())
        throw exchange::SchemaError("lbm_output: hydro_force has " + std::to_string(f.size() / 2) +
                                    " nodes, the lattice has " + std::to_string(g_.nodes()));
    std::vector<double> force(2 * n_bodies_, 0.0), torque(n_bodies_, 0.0);
    const auto psm = static_cast<uint8_t>(NodeKind::PartiallySaturated);
    // Per circle in parallel (each its own slot), then summed per body in circle order.
    const size_t nc = boxes_.size();
    circle_load_.resize(3 * nc);
    for_each_index(static_cast<int64_t>(nc), nc > kParallelCircles, [&](int64_t ci) {
        const auto c = static_cast<size_t>(ci);
        const Box& bx = boxes_[c];
        const size_t b = bx.body;
        const double* a = area_.data() + first_[c];
        double fx_b = 0, fy_b = 0, t_b = 0;
        for (long j = bx.j0; j <= bx.j1; ++j) {
            const double ry = node_y_[static_cast<size_t>(j)] - body_y_[b];
            const size_t row = static_cast<size_t>(j) * g_.nx;
            for (long i = bx.i0; i <= bx.i1; ++i, ++a) {
                const size_t n = row + static_cast<size_t>(i);
                if (*a <= 0 || kind_[n] != psm)
                    continue;
                const double w = *a / node_area_[n];
                const double fx = w * f[2 * n], fy = w * f[2 * n + 1];
                const double rx = node_x_[static_cast<size_t>(i)] - body_x_[b];
                fx_b += fx;
                fy_b += fy;
                t_b += rx * fy - ry * fx;
            }
        }
        circle_load_[3 * c] = fx_b;
        circle_load_[3 * c + 1] = fy_b;
        circle_load_[3 * c + 2] = t_b;
    });
    for (size_t c = 0; c < nc; ++c) {
        const size_t b = boxes_[c].body;
        force[2 * b] += circle_load_[3 * c];
        force[2 * b + 1] += circle_load_[3 * c + 1];
        torque[b] += circle_load_[3 * c + 2];
    }
    dem_input.step = lbm_output.step;
    dem_input.time_s = lbm_output.time_s;
    dem_input.put("body_force", std::move(force), {n_bodies_, 2});
    dem_input.put("body_torque", std::move(torque), {n_bodies_});
}

} // namespace mush::coupler

#include "io/snapshot.hpp"

#include "common/error.hpp"
#include "common/h5io.hpp"
#include "common/run_directory.hpp"
#include "common/xdmf.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace mush::dem::io {

namespace h5 = mush::h5;

namespace {
std::vector<double> flat(const std::vector<Vec2>& v) {
    std::vector<double> out;
    out.reserve(2 * v.size());
    for (const auto& x : v) {
        out.push_back(x.x());
        out.push_back(x.y());
    }
    return out;
}
std::vector<Vec2> unflat(const std::vector<double>& v) {
    std::vector<Vec2> out(v.size() / 2);
    for (size_t k = 0; k < out.size(); ++k)
        out[k] = {v[2 * k], v[2 * k + 1]};
    return out;
}
template <typename T, typename U>
std::vector<T> cast(const std::vector<U>& v) {
    return std::vector<T>(v.begin(), v.end());
}
void w1(hid_t g, const std::string& name, const std::vector<double>& v, const char* units) {
    h5::write(g, name, v, {v.size()}, units);
}
void w2(hid_t g, const std::string& name, const std::vector<Vec2>& v, const char* units) {
    h5::write(g, name, flat(v), {v.size(), 2}, units);
}
void wi(hid_t g, const std::string& name, const std::vector<int64_t>& v) {
    h5::write(g, name, v, {v.size()}, "1");
}
std::vector<Vec2> r2(hid_t g, const std::string& name) {
    std::vector<hsize_t> shape;
    auto v = h5::read<double>(g, name, &shape, 2);
    if (shape[1] != 2)
        throw InputError("dataset '" + name + "' in '" + h5::file_name(g) + "' is [" +
                         std::to_string(shape[0]) + ", " + std::to_string(shape[1]) +
                         "]; expected [n, 2] (x, y)");
    return unflat(v);
}

std::string number(double x) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.6g", x);
    return buf;
}

// A snapshot is outside input: every array a loop will index, every code and every number is
// checked here, naming the file, the dataset, the value and what is expected.
struct SnapshotCheck {
    std::string file;
    [[noreturn]] void fail(const std::string& what) const {
        throw InputError("snapshot '" + file + "': " + what);
    }
    void length(const std::string& dataset, size_t got, size_t want, const std::string& of) const {
        if (got != want)
            fail("'" + dataset + "' has " + std::to_string(got) + " entries; expected " +
                 std::to_string(want) + " (" + of + ")");
    }
    void finite(const std::string& dataset, const std::vector<double>& v) const {
        for (size_t k = 0; k < v.size(); ++k)
            if (!std::isfinite(v[k]))
                fail("'" + dataset + "' element " + std::to_string(k) + " is " + number(v[k]) +
                     "; expected a finite number");
    }
    void finite(const std::string& dataset, const std::vector<Vec2>& v) const {
        for (size_t k = 0; k < v.size(); ++k)
            if (!std::isfinite(v[k].x()) || !std::isfinite(v[k].y()))
                fail("'" + dataset + "' row " + std::to_string(k) + " is (" + number(v[k].x()) +
                     ", " + number(v[k].y()) + "); expected finite numbers");
    }
    void at_least(const std::string& dataset, const std::vector<double>& v, double lo,
                  const std::string& unit) const {
        const std::string u = unit.empty() ? "" : " " + unit;
        for (size_t k = 0; k < v.size(); ++k)
            if (!(v[k] >= lo) || !std::isfinite(v[k]))
                fail("'" + dataset + "' element " + std::to_string(k) + " is " + number(v[k]) + u +
                     "; expected finite and >= " + number(lo) + u);
    }
    // Lengths of a sample in metres: within 1 km (beyond that a unit error or a blown-up state,
    // and the neighbour grid's cell indices overflow).
    static constexpr double max_length_m = 1e3;
    void length_m(const std::string& dataset, const std::vector<double>& v) const {
        for (size_t k = 0; k < v.size(); ++k)
            if (!(std::abs(v[k]) <= max_length_m))
                fail("'" + dataset + "' element " + std::to_string(k) + " is " + number(v[k]) +
                     " m; expected |x| <= " + number(max_length_m) + " m");
    }
    void length_m(const std::string& dataset, const std::vector<Vec2>& v) const {
        for (size_t k = 0; k < v.size(); ++k)
            if (!(std::abs(v[k].x()) <= max_length_m) || !(std::abs(v[k].y()) <= max_length_m))
                fail("'" + dataset + "' row " + std::to_string(k) + " is (" + number(v[k].x()) +
                     ", " + number(v[k].y()) + ") m; expected |x|, |y| <= " + number(max_length_m) +
                     " m");
    }
    // The contact search bins circles in cells as wide as the largest diameter (or more): a
    // sample spread far wider than its grains would need more cells than memory holds (found by
    // fuzz_snapshot_edits: 870 GB for circles 1e-4 m wide spread over 1 km).
    void sparse(const Bodies& b, const Circles& c) const {
        if (c.radius.size() < 2 || b.position.empty())
            return;
        double r_max = 0, reach = 0;
        for (size_t k = 0; k < c.radius.size(); ++k) {
            r_max = std::max(r_max, c.radius[k]);
            reach = std::max(reach, c.offset[k].norm());
        }
        Vec2 lo = b.position[0], hi = b.position[0];
        for (const auto& p : b.position)
            lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
        for (const auto& p : c.position)
            lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
        const double cell = 2 * r_max;
        const double cells =
            ((hi.x() - lo.x() + 2 * reach) / cell + 1) * ((hi.y() - lo.y() + 2 * reach) / cell + 1);
        const double allowed = std::max(double(1 << 24), 64.0 * double(c.radius.size()));
        if (!(cells <= allowed))
            fail("the circles span " + number(hi.x() - lo.x()) + " m x " + number(hi.y() - lo.y()) +
                 " m, " + number(cells) + " contact-search cells of their largest diameter " +
                 number(cell) + " m; expected at most " + number(allowed) +
                 " (a sample this sparse is a unit error or a blown-up state)");
    }
    // Each value in [lo, hi) (an index or a code).
    void index(const std::string& dataset, const std::vector<int64_t>& v, int64_t lo, int64_t hi,
               const std::string& meaning) const {
        for (size_t k = 0; k < v.size(); ++k)
            if (v[k] < lo || v[k] >= hi)
                fail("'" + dataset + "' element " + std::to_string(k) + " is " +
                     std::to_string(v[k]) + "; expected " + meaning + " in [" + std::to_string(lo) +
                     ", " + std::to_string(hi - 1) + "]");
    }
};

// Parameters that may be negative (a direction, a signed force); every other one is >= 0.
bool parameter_may_be_negative(const std::string& name) {
    return name == "gravity_x" || name == "gravity_y" || name == "membrane_force";
}

// Every Parameters field as a named attribute (so a restart needs no INI file).
template <typename F>
void each_parameter(Parameters& p, F&& f) {
    f("thickness", p.thickness);
    f("dt", p.dt);
    f("dt_safety", p.dt_safety);
    f("local_damping", p.local_damping);
    f("gravity_x", p.gravity.x());
    f("gravity_y", p.gravity.y());
    f("liquid_density", p.liquid_density);
    f("skin", p.skin);
    f("membrane_force", p.membrane_force);
    f("window_friction", p.window_friction);
    double membrane_relative = p.membrane_relative ? 1 : 0;
    f("membrane_relative", membrane_relative);
    p.membrane_relative = membrane_relative != 0;
    double membrane_grain_plastic = p.membrane_grain_plastic ? 1 : 0;
    f("membrane_grain_plastic", membrane_grain_plastic);
    p.membrane_grain_plastic = membrane_grain_plastic != 0;
    auto& c = p.contact;
    double plastic = c.plastic ? 1 : 0;
    f("contact.plastic", plastic);
    c.plastic = plastic != 0;
    f("contact.kn_elastic", c.kn_elastic);
    f("contact.kn_plastic", c.kn_plastic);
    f("contact.yield_overlap", c.yield_overlap);
    f("contact.kn_membrane", c.kn_membrane);
    f("contact.kn_wall", c.kn_wall);
    f("contact.kappa", c.kappa);
    f("contact.friction", c.friction);
    f("contact.wall_friction", c.wall_friction);
    f("contact.rolling", c.rolling);
    f("contact.wall_rolling", c.wall_rolling);
    auto& b = p.bond;
    f("bond.normal_stiffness_per_area", b.normal_stiffness_per_area);
    f("bond.kappa", b.kappa);
    f("bond.radius_multiplier", b.radius_multiplier);
    f("bond.tensile_strength", b.tensile_strength);
    f("bond.shear_strength", b.shear_strength);
}
} // namespace

void write_snapshot(const Simulation& sim, const std::filesystem::path& path) {
    AtomicFile out(path);
    {
        h5::Handle f = h5::create_file(out.temp_path());
        h5::attr(f, "time", sim.time());
        h5::attr(f, "step", int64_t(sim.step_count()));
        h5::attr(f, "thickness", sim.parameters().thickness);
        h5::attr(f, "units_note", std::string("SI; 2D forces are per body of thickness t"));
        const Bodies& B = sim.bodies();
        const Circles& C = sim.circles();
        {
            h5::Handle g = h5::open_or_create_group(f, "bodies");
            wi(g, "id", B.id);
            w2(g, "position", B.position, "m");
            w1(g, "angle", B.angle, "rad");
            w2(g, "velocity", B.velocity, "m/s");
            w1(g, "angular_velocity", B.angular_velocity, "rad/s");
            w1(g, "mass", B.mass, "kg");
            w1(g, "inertia", B.inertia, "kg m^2");
            std::vector<uint8_t> grp;
            for (auto x : B.group)
                grp.push_back(uint8_t(x));
            h5::write(g, "group", grp, {grp.size()}, "1");
            wi(g, "circle_begin", cast<int64_t>(B.circle_begin));
            w2(g, "external_force", sim.external_force(), "N");
            w1(g, "external_torque", sim.external_torque(), "N m");
        }
        {
            h5::Handle g = h5::open_or_create_group(f, "circles");
            wi(g, "body", cast<int64_t>(C.body));
            w2(g, "offset", C.offset, "m");
            w2(g, "position", C.position, "m");
            w1(g, "radius", C.radius, "m");
        }
        {
            h5::Handle g = h5::open_or_create_group(f, "walls");
            std::vector<double> ends, seg, target, gain, vmax;
            std::vector<Vec2> vel, normal, placed;
            std::vector<int64_t> mode, spans;
            for (const auto& w : sim.walls()) {
                ends.insert(ends.end(), {w.a.x(), w.a.y(), w.b.x(), w.b.y()});
                vel.push_back(w.velocity);
                placed.push_back(w.a_placed);
                normal.push_back(w.inward_normal);
                mode.push_back(int64_t(w.mode));
                target.push_back(w.target_stress);
                gain.push_back(w.servo_gain);
                vmax.push_back(w.servo_max_speed);
                spans.insert(spans.end(), {w.span_wall_a, w.span_wall_b});
            }
            const size_t nw = sim.walls().size();
            h5::write(g, "endpoints", ends, {nw, 4}, "m");
            h5::write(g, "segment_xy", ends, {2 * nw, 2}, "m");
            w2(g, "velocity", vel, "m/s");
            w2(g, "placed_endpoint_a", placed, "m");
            w2(g, "inward_normal", normal, "1");
            wi(g, "mode", mode);
            w1(g, "target_stress", target, "N/m");
            w1(g, "servo_gain", gain, "1");
            w1(g, "servo_max_speed", vmax, "m/s");
            h5::write(g, "span_walls", spans, {nw, 2}, "1");
        }
        {
            h5::Handle g = h5::open_or_create_group(f, "membrane");
            wi(g, "body", cast<int64_t>(sim.membrane_chain()));
        }
        {
            h5::Handle g = h5::open_or_create_group(f, "contacts");
            const auto cv = sim.contacts();
            std::vector<int64_t> ci, cj;
            std::vector<Vec2> point, normal, force, seg;
            std::vector<double> mag, overlap, res;
            std::vector<uint8_t> bonded;
            for (const auto& c : cv) {
                ci.push_back(c.circle_i);
                cj.push_back(c.circle_j);
                point.push_back(c.point);
                normal.push_back(c.normal);
                force.push_back(c.force_on_j);
                mag.push_back(c.force_on_j.norm());
                overlap.push_back(c.overlap);
                res.push_back(c.residual_overlap);
                bonded.push_back(c.bonded ? 1 : 0);
                seg.push_back(c.circle_i >= 0 ? C.position[size_t(c.circle_i)] : c.point);
                seg.push_back(C.position[size_t(c.circle_j)]);
            }
            wi(g, "circle_i", ci);
            wi(g, "circle_j", cj);
            w2(g, "point", point, "m");
            w2(g, "normal", normal, "1");
            w2(g, "force", force, "N");
            w1(g, "force_magnitude", mag, "N");
            w1(g, "overlap", overlap, "m");
            w1(g, "residual_overlap", res, "m");
            h5::write(g, "bonded", bonded, {bonded.size()}, "1");
            w2(g, "segment_xy", seg, "m");
        }
        {
            h5::Handle g = h5::open_or_create_group(f, "bonds");
            std::vector<int64_t> a, b;
            std::vector<double> r, fn, fs, m;
            std::vector<uint8_t> broken;
            for (const auto& bd : sim.bonds()) {
                a.push_back(bd.circle_a);
                b.push_back(bd.circle_b);
                r.push_back(bd.radius);
                fn.push_back(bd.normal_force);
                fs.push_back(bd.shear_force);
                m.push_back(bd.moment);
                broken.push_back(bd.broken ? 1 : 0);
            }
            wi(g, "circle_a", a);
            wi(g, "circle_b", b);
            w1(g, "radius", r, "m");
            w1(g, "normal_force", fn, "N");
            w1(g, "shear_force", fs, "N");
            w1(g, "moment", m, "N m");
            h5::write(g, "broken", broken, {broken.size()}, "1");
        }
        {
            h5::Handle g = h5::open_or_create_group(f, "history");
            std::vector<int64_t> pair, wpair;
            std::vector<double> res, fs, mr, wfs, wmr;
            for (const auto& s : sim.pair_states()) {
                pair.insert(pair.end(), {s.pair.i, s.pair.j});
                res.push_back(s.normal.residual_overlap);
                fs.push_back(s.shear_force);
                mr.push_back(s.rolling_moment);
            }
            for (const auto& s : sim.wall_pair_states()) {
                wpair.insert(wpair.end(), {s.circle, s.wall});
                wfs.push_back(s.shear_force);
                wmr.push_back(s.rolling_moment);
            }
            h5::write(g, "pair", pair, {res.size(), 2}, "1");
            w1(g, "residual_overlap", res, "m");
            w1(g, "shear_force", fs, "N");
            w1(g, "rolling_moment", mr, "N m");
            h5::write(g, "wall_pair", wpair, {wfs.size(), 2}, "1");
            w1(g, "wall_shear_force", wfs, "N");
            w1(g, "wall_rolling_moment", wmr, "N m");
        }
        {
            h5::Handle g = h5::open_or_create_group(f, "parameters");
            Parameters p = sim.parameters();
            each_parameter(p, [&](const char* name, double& v) { h5::attr(g, name, v); });
        }
        h5::close_written(f, path);
    }
    out.commit();
}

Simulation read_snapshot(const std::filesystem::path& path) {
    h5::Handle f = h5::open_file(path);
    const SnapshotCheck check{path.string()};
    Parameters p;
    {
        h5::Handle g = h5::open_group(f, "parameters");
        double gx = 0, gy = 0;
        each_parameter(p, [&](const char* name, double& v) {
            // Snapshots from before the buoyancy, window-friction, membrane-reference and
            // membrane-grain-law options have none of them: off.
            if ((std::string(name) == "liquid_density" || std::string(name) == "window_friction" ||
                 std::string(name) == "membrane_relative" ||
                 std::string(name) == "membrane_grain_plastic") &&
                !h5::has_attr(g, name)) {
                v = 0;
                return;
            }
            v = h5::read_attr_double(g, name);
            if (!std::isfinite(v) || (v < 0 && !parameter_may_be_negative(name)))
                check.fail("parameter '" + std::string(name) + "' is " + number(v) +
                           (parameter_may_be_negative(name) ? "; expected a finite number"
                                                            : "; expected finite and >= 0"));
            if (std::string(name) == "gravity_x")
                gx = v;
            if (std::string(name) == "gravity_y")
                gy = v;
        });
        p.gravity = {gx, gy};
        p.contact.plastic = h5::read_attr_double(g, "contact.plastic") != 0;
    }
    Simulation sim(p);
    Bodies B;
    Circles C;
    {
        h5::Handle g = h5::open_group(f, "bodies");
        B.id = h5::read<int64_t>(g, "id", nullptr, 1);
        B.position = r2(g, "position");
        B.angle = h5::read<double>(g, "angle", nullptr, 1);
        B.velocity = r2(g, "velocity");
        B.angular_velocity = h5::read<double>(g, "angular_velocity", nullptr, 1);
        B.mass = h5::read<double>(g, "mass", nullptr, 1);
        B.inertia = h5::read<double>(g, "inertia", nullptr, 1);
        for (auto x : h5::read<uint8_t>(g, "group", nullptr, 1))
            B.group.push_back(BodyGroup(x));
        B.circle_begin = cast<int32_t>(h5::read<int64_t>(g, "circle_begin", nullptr, 1));
        const size_t n = B.id.size();
        if (B.position.size() != n || B.angle.size() != n || B.velocity.size() != n ||
            B.mass.size() != n || B.inertia.size() != n || B.group.size() != n ||
            B.circle_begin.size() != n + 1)
            throw InputError("snapshot '" + path.string() +
                             "': /bodies datasets disagree in length");
    }
    {
        h5::Handle g = h5::open_group(f, "circles");
        C.body = cast<int32_t>(h5::read<int64_t>(g, "body", nullptr, 1));
        C.offset = r2(g, "offset");
        C.position = r2(g, "position");
        C.radius = h5::read<double>(g, "radius", nullptr, 1);
        if (C.offset.size() != C.body.size() || C.radius.size() != C.body.size() ||
            size_t(B.circle_begin.back()) != C.body.size())
            throw InputError("snapshot '" + path.string() + "': /circles datasets disagree");
        check.length_m("bodies/position", B.position);
        check.length_m("circles/offset", C.offset);
        check.length_m("circles/position", C.position);
        check.length_m("circles/radius", C.radius);
        check.sparse(B, C);
    }
    std::vector<Vec2> ext_f;
    std::vector<double> ext_t;
    {
        h5::Handle g = h5::open_group(f, "bodies");
        ext_f = r2(g, "external_force");
        ext_t = h5::read<double>(g, "external_torque", nullptr, 1);
        check.finite("bodies/external_force", ext_f);
        check.finite("bodies/external_torque", ext_t);
    }
    sim.set_state(std::move(B), std::move(C));
    sim.set_external_loads(ext_f, ext_t);
    {
        h5::Handle g = h5::open_group(f, "walls");
        std::vector<hsize_t> ends_shape;
        const auto ends = h5::read<double>(g, "endpoints", &ends_shape, 2);
        const auto vel = r2(g, "velocity");
        const auto normal = r2(g, "inward_normal");
        const auto mode = h5::read<int64_t>(g, "mode", nullptr, 1);
        const auto target = h5::read<double>(g, "target_stress", nullptr, 1);
        const auto gain = h5::read<double>(g, "servo_gain", nullptr, 1);
        const auto vmax = h5::read<double>(g, "servo_max_speed", nullptr, 1);
        const auto spans = h5::read<int64_t>(g, "span_walls", nullptr, 2);
        const size_t w = ends_shape[0];
        const std::string per_wall = "one per wall of walls/endpoints";
        check.length("walls/endpoints", ends_shape[1], 4, "columns: x0 y0 x1 y1");
        check.length("walls/velocity", vel.size(), w, per_wall);
        check.length("walls/inward_normal", normal.size(), w, per_wall);
        check.length("walls/mode", mode.size(), w, per_wall);
        check.length("walls/target_stress", target.size(), w, per_wall);
        check.length("walls/servo_gain", gain.size(), w, per_wall);
        check.length("walls/servo_max_speed", vmax.size(), w, per_wall);
        check.length("walls/span_walls", spans.size(), 2 * w, "two per wall");
        check.finite("walls/endpoints", ends);
        check.length_m("walls/endpoints", ends);
        check.finite("walls/velocity", vel);
        check.finite("walls/inward_normal", normal);
        check.finite("walls/target_stress", target);
        check.at_least("walls/servo_gain", gain, 0, "");
        check.at_least("walls/servo_max_speed", vmax, 0, "m/s");
        check.index("walls/mode", mode, 0, 2, "a wall mode (0 prescribed, 1 servo)");
        // -1: the wall's own length; otherwise the index of another wall.
        check.index("walls/span_walls", spans, -1, static_cast<int64_t>(w), "-1 or a wall index");
        for (size_t k = 0; k < w; ++k)
            if (normal[k].norm() < 0.5)
                check.fail("'walls/inward_normal' row " + std::to_string(k) + " has length " +
                           number(normal[k].norm()) + "; expected a unit vector");
        for (size_t k = 0; k < vel.size(); ++k) {
            Wall w;
            w.a = {ends[4 * k], ends[4 * k + 1]};
            w.b = {ends[4 * k + 2], ends[4 * k + 3]};
            w.velocity = vel[k];
            w.inward_normal = normal[k];
            w.mode = WallMode(mode[k]);
            w.target_stress = target[k];
            w.servo_gain = gain[k];
            w.servo_max_speed = vmax[k];
            w.span_wall_a = int(spans[2 * k]);
            w.span_wall_b = int(spans[2 * k + 1]);
            sim.add_wall(w);
        }
        // Snapshots before 2026-12-24 lack it: their walls count as placed where they are.
        if (h5::exists(g, "placed_endpoint_a")) {
            const auto placed = r2(g, "placed_endpoint_a");
            check.length("walls/placed_endpoint_a", placed.size(), w, per_wall);
            check.finite("walls/placed_endpoint_a", placed);
            for (size_t k = 0; k < w; ++k)
                sim.walls()[k].a_placed = placed[k];
        }
    }
    {
        h5::Handle g = h5::open_group(f, "membrane");
        const auto chain = h5::read<int64_t>(g, "body", nullptr, 1);
        if (!chain.empty())
            sim.set_membrane(cast<int32_t>(chain));
    }
    {
        h5::Handle g = h5::open_group(f, "bonds");
        const auto a = h5::read<int64_t>(g, "circle_a", nullptr, 1);
        const auto b = h5::read<int64_t>(g, "circle_b", nullptr, 1);
        const auto fn = h5::read<double>(g, "normal_force", nullptr, 1);
        const auto fs = h5::read<double>(g, "shear_force", nullptr, 1);
        const auto m = h5::read<double>(g, "moment", nullptr, 1);
        const auto broken = h5::read<uint8_t>(g, "broken", nullptr, 1);
        const std::string per_bond = "one per bond of bonds/circle_a";
        check.length("bonds/circle_b", b.size(), a.size(), per_bond);
        check.length("bonds/normal_force", fn.size(), a.size(), per_bond);
        check.length("bonds/shear_force", fs.size(), a.size(), per_bond);
        check.length("bonds/moment", m.size(), a.size(), per_bond);
        check.length("bonds/broken", broken.size(), a.size(), per_bond);
        check.finite("bonds/normal_force", fn);
        check.finite("bonds/shear_force", fs);
        check.finite("bonds/moment", m);
        const auto circles = static_cast<int64_t>(sim.circles().size());
        check.index("bonds/circle_a", a, 0, circles, "a circle index");
        check.index("bonds/circle_b", b, 0, circles, "a circle index");
        for (size_t k = 0; k < a.size(); ++k) {
            sim.add_bond(int32_t(a[k]), int32_t(b[k]));
            auto& bd = sim.mutable_bonds().back();
            bd.normal_force = fn[k];
            bd.shear_force = fs[k];
            bd.moment = m[k];
            bd.broken = broken[k] != 0;
        }
    }
    std::vector<PairState> pairs;
    std::vector<WallPairState> wall_pairs;
    {
        h5::Handle g = h5::open_group(f, "history");
        const auto pair = h5::read<int64_t>(g, "pair", nullptr, 2);
        const auto res = h5::read<double>(g, "residual_overlap", nullptr, 1);
        const auto fs = h5::read<double>(g, "shear_force", nullptr, 1);
        const auto mr = h5::read<double>(g, "rolling_moment", nullptr, 1);
        const std::string per_pair = "one per contact of history/pair";
        check.length("history/pair", pair.size(), 2 * res.size(), "two circles per contact");
        check.length("history/shear_force", fs.size(), res.size(), per_pair);
        check.length("history/rolling_moment", mr.size(), res.size(), per_pair);
        check.finite("history/residual_overlap", res);
        check.finite("history/shear_force", fs);
        check.finite("history/rolling_moment", mr);
        for (size_t k = 0; k < res.size(); ++k) {
            PairState s;
            s.pair = {int32_t(pair[2 * k]), int32_t(pair[2 * k + 1])};
            s.normal.residual_overlap = res[k];
            s.shear_force = fs[k];
            s.rolling_moment = mr[k];
            pairs.push_back(s);
        }
        const auto wpair = h5::read<int64_t>(g, "wall_pair", nullptr, 2);
        const auto wfs = h5::read<double>(g, "wall_shear_force", nullptr, 1);
        const auto wmr = h5::read<double>(g, "wall_rolling_moment", nullptr, 1);
        check.length("history/wall_pair", wpair.size(), 2 * wfs.size(),
                     "circle and wall per wall contact");
        check.length("history/wall_rolling_moment", wmr.size(), wfs.size(),
                     "one per wall contact of history/wall_shear_force");
        check.finite("history/wall_shear_force", wfs);
        check.finite("history/wall_rolling_moment", wmr);
        for (size_t k = 0; k < wfs.size(); ++k)
            wall_pairs.push_back(
                {int32_t(wpair[2 * k]), int32_t(wpair[2 * k + 1]), wfs[k], wmr[k]});
    }
    const int64_t step = h5::read_attr_int(f, "step");
    if (step < 0 || step > (int64_t{1} << 53)) // time counts in steps of dt in a double
        check.fail("step " + std::to_string(step) + "; expected in [0, 2^53]");
    sim.restore(h5::read_attr_double(f, "time"), step, std::move(pairs), std::move(wall_pairs));
    return sim;
}

void XdmfSeries::add(const Simulation& sim, const std::string& h5_name) {
    entries_.push_back({sim.time(), h5_name, sim.bodies().size(), sim.circles().size(),
                        sim.contacts().size(), sim.walls().size()});
    mush::xdmf::Collection grains("grains"), bodies("bodies"), chains("force_chains"),
        walls("walls");
    for (const auto& e : entries_) {
        const std::string f = e.file + ":";
        mush::xdmf::PointSet c;
        c.time = e.time;
        c.n = e.n_circles;
        c.xy_ref = f + "/circles/position";
        c.attributes.push_back({"radius", f + "/circles/radius", {e.n_circles}});
        c.attributes.push_back({"body", f + "/circles/body", {e.n_circles}, false, "Int", 8});
        grains.add(c);
        mush::xdmf::PointSet b;
        b.time = e.time;
        b.n = e.n_bodies;
        b.xy_ref = f + "/bodies/position";
        b.attributes.push_back({"velocity", f + "/bodies/velocity", {e.n_bodies, 2}, true});
        b.attributes.push_back({"angle", f + "/bodies/angle", {e.n_bodies}});
        b.attributes.push_back({"angular_velocity", f + "/bodies/angular_velocity", {e.n_bodies}});
        b.attributes.push_back({"group", f + "/bodies/group", {e.n_bodies}, false, "UChar", 1});
        bodies.add(b);
        mush::xdmf::SegmentSet s;
        s.time = e.time;
        s.n = e.n_contacts;
        s.xy_ref = f + "/contacts/segment_xy";
        s.attributes.push_back(
            {"force_magnitude", f + "/contacts/force_magnitude", {e.n_contacts}});
        s.attributes.push_back({"overlap", f + "/contacts/overlap", {e.n_contacts}});
        chains.add(s);
        mush::xdmf::SegmentSet w;
        w.time = e.time;
        w.n = e.n_walls;
        w.xy_ref = f + "/walls/segment_xy";
        walls.add(w);
    }
    grains.write(dir_ / "grains.xmf");
    bodies.write(dir_ / "bodies.xmf");
    chains.write(dir_ / "force_chains.xmf");
    walls.write(dir_ / "walls.xmf");
}

} // namespace mush::dem::io

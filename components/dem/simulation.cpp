#include "simulation.hpp"

#include "common/error.hpp"
#include "common/index_loops.hpp"
#include "contact/normal_elastic_plastic.hpp"
#include "contact/normal_linear.hpp"
#include "contact/window_friction.hpp"
#include "integrate/central_difference.hpp"
#include "membrane/membrane_constraint.hpp"
#include "walls/servo.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numeric>
#include <string>

namespace mush::dem {

namespace {
// m: the bond beam's depth. Table 3's bond stiffness and strengths are PFC2D's, per 1 m of
// thickness, as the contacts' N/m are; dem.thickness gives the grains their mass only, so the
// membrane keeps the same stiffness against the contacts whatever mass the grains are given.
constexpr double kBondThickness = 1.0;

// Below this many items a loop runs on one thread: a parallel region costs microseconds (much
// more on an oversubscribed machine), more than a few thousand contacts take to evaluate.
constexpr int64_t kParallelMin = 4096; // common/index_loops.hpp forks no team below it

// Closest point to p on segment [a, b].
Vec2 closest_on_segment(const Vec2& p, const Vec2& a, const Vec2& b) {
    const Vec2 ab = b - a;
    const double L2 = ab.squaredNorm();
    if (L2 <= 0)
        return a;
    const double s = std::clamp((p - a).dot(ab) / L2, 0.0, 1.0);
    return a + s * ab;
}
} // namespace

Simulation::Simulation(Parameters p) { set_parameters(p); }

void Simulation::set_parameters(const Parameters& p) {
    // The same ranges the options take (app/config.cpp): a snapshot's stored parameters come
    // here too, and are checked only to be finite there (kappa 0 is an infinite shear
    // stiffness, NaN forces reported as an unstable dt; damping above 1 feeds energy in).
    const auto need = [](bool ok, const std::string& what, double v) {
        if (!ok)
            throw InputError("dem parameters: " + what + ", not " + std::to_string(v));
    };
    const auto& cp = p.contact;
    need(p.thickness > 0 && std::isfinite(p.thickness), "thickness must be > 0 m", p.thickness);
    need(p.dt >= 0 && std::isfinite(p.dt), "dt must be finite and >= 0 s (0: dt_safety * critical)",
         p.dt);
    need(p.dt > 0 || (p.dt_safety > 0 && p.dt_safety <= 1),
         "dt_safety must lie in (0, 1] when dt = 0", p.dt_safety);
    need(p.local_damping >= 0 && p.local_damping < 1, "local damping must lie in [0, 1)",
         p.local_damping);
    need(cp.kn_elastic > 0 && std::isfinite(cp.kn_elastic), "k_n,e must be > 0 N/m", cp.kn_elastic);
    need(cp.kappa > 0 && std::isfinite(cp.kappa), "kappa (k_n / k_s) must be > 0", cp.kappa);
    for (const auto& [name, v] : {std::pair{"k_n,p", cp.kn_plastic},
                                  {"k_n,mem", cp.kn_membrane},
                                  {"k_n,wall", cp.kn_wall},
                                  {"U_y - U_0", cp.yield_overlap},
                                  {"friction", cp.friction},
                                  {"rolling", cp.rolling},
                                  {"wall friction", cp.wall_friction},
                                  {"wall rolling", cp.wall_rolling}})
        need(v >= 0 && std::isfinite(v), std::string(name) + " must be finite and >= 0", v);
    params_ = p;
    gravity_mass_.clear();
    critical_dt_ = 0;
    const auto& c = p.contact;
    std::shared_ptr<const NormalLaw> grain;
    if (c.plastic)
        grain = std::make_shared<ElasticPlasticNormal>(c.kn_elastic, c.kn_plastic, c.yield_overlap);
    else
        grain = std::make_shared<LinearNormal>(c.kn_elastic);
    models_[size_t(PairKind::GrainGrain)] =
        std::make_shared<ContactModel>(grain, c.kappa, c.friction, c.rolling);
    models_[size_t(PairKind::Membrane)] = std::make_shared<ContactModel>(
        std::make_shared<LinearNormal>(c.kn_membrane), c.kappa, c.friction, c.rolling);
    models_[size_t(PairKind::GrainWall)] = std::make_shared<ContactModel>(
        std::make_shared<LinearNormal>(c.kn_wall), c.kappa, c.wall_friction, c.wall_rolling);
    bond_sections_.clear();
    for (const auto& b : bonds_)
        bond_sections_.push_back(bond_section(params_.bond, circles_.radius[size_t(b.circle_a)],
                                              circles_.radius[size_t(b.circle_b)], kBondThickness));
    need_rebuild_ = true;
}

int32_t Simulation::add_body(const std::vector<CircleShape>& world, double density,
                             BodyGroup group, int64_t id) {
    if (!(density > 0))
        throw InputError("body density must be > 0 kg/m^3");
    const AreaMoments m = union_moments(world);
    const auto b = int32_t(bodies_.size());
    bodies_.id.push_back(id >= 0 ? id : b);
    bodies_.position.push_back(m.centroid);
    bodies_.angle.push_back(0);
    bodies_.velocity.push_back({0, 0});
    bodies_.angular_velocity.push_back(0);
    bodies_.mass.push_back(density * m.area * params_.thickness);
    bodies_.inertia.push_back(density * m.polar_about_centroid * params_.thickness);
    bodies_.group.push_back(group);
    for (const auto& c : world) {
        circles_.body.push_back(b);
        circles_.offset.push_back(c.center - m.centroid);
        circles_.radius.push_back(c.radius);
        circles_.position.push_back(c.center);
    }
    bodies_.circle_begin.push_back(int32_t(circles_.size()));
    ext_force_.push_back({0, 0});
    ext_torque_.push_back(0);
    gravity_mass_.clear();
    critical_dt_ = 0;
    need_rebuild_ = true;
    return b;
}

int32_t Simulation::add_wall(const Wall& w) {
    walls_.push_back(w);
    walls_.back().a_placed = w.a;
    need_rebuild_ = true;
    return int32_t(walls_.size() - 1);
}

void Simulation::remove_walls() {
    walls_.clear();
    wall_pairs_.clear();
    need_rebuild_ = true;
}

void Simulation::add_bond(int32_t a, int32_t b) {
    if (a < 0 || b < 0 || size_t(a) >= circles_.size() || size_t(b) >= circles_.size() ||
        circles_.body[size_t(a)] == circles_.body[size_t(b)])
        throw InputError("a bond needs two circles of different bodies");
    ParallelBond bond;
    bond.circle_a = a;
    bond.circle_b = b;
    const BondSection s = bond_section(params_.bond, circles_.radius[size_t(a)],
                                       circles_.radius[size_t(b)], kBondThickness);
    bond.radius = s.radius;
    bonds_.push_back(bond);
    bond_sections_.push_back(s);
    critical_dt_ = 0;
    bonds_changed_ = true;
}

void Simulation::set_membrane(std::vector<int32_t> chain) {
    for (int32_t b : chain)
        if (b < 0 || size_t(b) >= bodies_.size())
            throw InputError("membrane chain names body " + std::to_string(b) + " of " +
                             std::to_string(bodies_.size()));
    // Orientation from the signed area of the polygon through the centroids.
    double area2 = 0;
    for (size_t k = 0; k < chain.size(); ++k) {
        const Vec2& p = bodies_.position[size_t(chain[k])];
        const Vec2& q = bodies_.position[size_t(chain[(k + 1) % chain.size()])];
        area2 += cross(p, q);
    }
    if (area2 < 0)
        std::reverse(chain.begin(), chain.end());
    for (int32_t b : chain)
        bodies_.group[size_t(b)] = BodyGroup::Membrane;
    membrane_ = std::move(chain);
    need_rebuild_ = true;
}

void Simulation::set_external_loads(std::vector<Vec2> f, std::vector<double> t) {
    if (f.size() != bodies_.size() || t.size() != bodies_.size())
        throw InputError("external loads need one force and one torque per body (" +
                         std::to_string(bodies_.size()) + "), got " + std::to_string(f.size()) +
                         " and " + std::to_string(t.size()));
    ext_force_ = std::move(f);
    ext_torque_ = std::move(t);
}

double Simulation::critical_timestep() const {
    double k = std::max({params_.contact.kn_elastic, params_.contact.kn_membrane,
                         params_.contact.kn_wall});
    for (const auto& s : bond_sections_)
        k = std::max(k, params_.bond.normal_stiffness_per_area * s.area);
    double dt = std::numeric_limits<double>::infinity();
    for (size_t b = 0; b < bodies_.size(); ++b) {
        double reach = 0;
        for (int32_t c = bodies_.circle_begin[b]; c < bodies_.circle_begin[b + 1]; ++c)
            reach = std::max(reach, circles_.offset[size_t(c)].norm() + circles_.radius[size_t(c)]);
        dt = std::min(dt, std::sqrt(bodies_.mass[b] / k));
        dt = std::min(dt, std::sqrt(bodies_.inertia[b] / (k * reach * reach)));
    }
    return dt;
}

double Simulation::dt() const {
    if (params_.dt > 0)
        return params_.dt;
    if (!(critical_dt_ > 0))
        critical_dt_ = critical_timestep();
    return params_.dt_safety * critical_dt_;
}

PairKind Simulation::kind_of(int32_t ci, int32_t cj) const {
    const bool mi = bodies_.group[size_t(circles_.body[size_t(ci)])] == BodyGroup::Membrane;
    const bool mj = bodies_.group[size_t(circles_.body[size_t(cj)])] == BodyGroup::Membrane;
    if (mi && mj)
        return PairKind::Membrane;
    if (mi || mj)
        return params_.membrane_grain_plastic ? PairKind::GrainGrain : PairKind::Membrane;
    return PairKind::GrainGrain;
}

void Simulation::update_circle_positions() {
    // Per body: its rotation once for all its circles (a clump's two circles shared one cos/sin
    // pair computed twice), and none for a circle on the centroid (a disk), where rotating the
    // zero offset adds zero. The same numbers as rotate() per circle; bench_dem_pack: 4-5% less
    // time per step on the clump pack and on the disk pack.
    const auto nb = int64_t(bodies_.size());
    for_each_index(nb, nb >= kParallelMin, [&](int64_t bi) {
        const auto b = size_t(bi);
        const Vec2 centre = bodies_.position[b];
        const auto c0 = size_t(bodies_.circle_begin[b]), c1 = size_t(bodies_.circle_begin[b + 1]);
        bool rotated = false;
        double cs = 1, sn = 0;
        for (size_t c = c0; c < c1; ++c) {
            const Vec2 o = circles_.offset[c];
            if (o.x() == 0 && o.y() == 0) {
                circles_.position[c] = centre;
                continue;
            }
            if (!rotated) {
                cs = std::cos(bodies_.angle[b]);
                sn = std::sin(bodies_.angle[b]);
                rotated = true;
            }
            circles_.position[c] = centre + Vec2{cs * o.x() - sn * o.y(), sn * o.x() + cs * o.y()};
        }
    });
}

bool Simulation::needs_rebuild() const {
    if (need_rebuild_ || circle_at_build_.size() != circles_.size() ||
        wall_at_build_.size() != walls_.size())
        return true;
    double max_circle = 0, max_wall = 0;
    for (size_t c = 0; c < circles_.size(); ++c)
        max_circle = std::max(max_circle, (circles_.position[c] - circle_at_build_[c]).squaredNorm());
    for (size_t w = 0; w < walls_.size(); ++w)
        max_wall = std::max(max_wall, (walls_[w].a - wall_at_build_[w]).squaredNorm());
    // Two circles approaching each other each move at most max_circle: 2 * d < skin.
    return 2 * std::sqrt(max_circle) + std::sqrt(max_wall) >= skin_;
}

void Simulation::rebuild() {
    ++rebuilds_;
    if (params_.skin > 0) {
        skin_ = params_.skin;
    } else {
        double mean = 0;
        for (double r : circles_.radius)
            mean += r;
        skin_ = 0.3 * (circles_.size() ? mean / double(circles_.size()) : 1.0);
    }
    // Circle pairs, carrying history over from the old list (both sorted by key).
    std::vector<CirclePair> found = find_circle_pairs(circles_, skin_);
    std::vector<PairState> old = std::move(pairs_);
    if (!pending_pairs_.empty()) {
        old = std::move(pending_pairs_);
        pending_pairs_.clear();
    }
    pairs_.clear();
    pairs_.reserve(found.size());
    size_t o = 0;
    for (const auto& p : found) {
        while (o < old.size() && old[o].pair.key() < p.key())
            ++o;
        PairState s;
        s.pair = p;
        if (o < old.size() && old[o].pair.key() == p.key())
            s = old[o];
        pairs_.push_back(s);
    }
    // Wall candidates: every circle within its radius plus the skin of a wall.
    std::vector<WallPairState> old_w = std::move(wall_pairs_);
    if (!pending_wall_pairs_.empty()) {
        old_w = std::move(pending_wall_pairs_);
        pending_wall_pairs_.clear();
    }
    wall_pairs_.clear();
    for (size_t c = 0; c < circles_.size(); ++c)
        for (size_t w = 0; w < walls_.size(); ++w) {
            const Vec2 q = closest_on_segment(circles_.position[c], walls_[w].a, walls_[w].b);
            if ((circles_.position[c] - q).norm() < circles_.radius[c] + skin_)
                wall_pairs_.push_back({int32_t(c), int32_t(w)});
        }
    o = 0;
    for (auto& s : wall_pairs_) {
        while (o < old_w.size() && old_w[o].key() < s.key())
            ++o;
        if (o < old_w.size() && old_w[o].key() == s.key())
            s = old_w[o];
    }
    // Gather lists per body (fixed order: pair index order).
    const size_t nb = bodies_.size();
    gather_begin_.assign(nb + 1, 0);
    for (const auto& s : pairs_) {
        ++gather_begin_[size_t(circles_.body[size_t(s.pair.i)]) + 1];
        ++gather_begin_[size_t(circles_.body[size_t(s.pair.j)]) + 1];
    }
    std::partial_sum(gather_begin_.begin(), gather_begin_.end(), gather_begin_.begin());
    gather_pairs_.resize(size_t(gather_begin_[nb]));
    {
        std::vector<int32_t> fill(gather_begin_.begin(), gather_begin_.end() - 1);
        for (size_t k = 0; k < pairs_.size(); ++k) {
            gather_pairs_[size_t(fill[size_t(circles_.body[size_t(pairs_[k].pair.i)])]++)] = {
                int32_t(k), 0};
            gather_pairs_[size_t(fill[size_t(circles_.body[size_t(pairs_[k].pair.j)])]++)] = {
                int32_t(k), 1};
        }
    }
    wall_gather_begin_.assign(nb + 1, 0);
    for (const auto& s : wall_pairs_)
        ++wall_gather_begin_[size_t(circles_.body[size_t(s.circle)]) + 1];
    std::partial_sum(wall_gather_begin_.begin(), wall_gather_begin_.end(),
                     wall_gather_begin_.begin());
    wall_gather_.resize(size_t(wall_gather_begin_[nb]));
    {
        std::vector<int32_t> fill(wall_gather_begin_.begin(), wall_gather_begin_.end() - 1);
        for (size_t k = 0; k < wall_pairs_.size(); ++k)
            wall_gather_[size_t(fill[size_t(circles_.body[size_t(wall_pairs_[k].circle)])]++)] =
                int32_t(k);
    }
    circle_at_build_ = circles_.position;
    wall_at_build_.resize(walls_.size());
    for (size_t w = 0; w < walls_.size(); ++w)
        wall_at_build_[w] = walls_[w].a;
    need_rebuild_ = false;
    bonds_changed_ = true; // body count may have changed
}

void Simulation::compute_forces() {
    const double dt = this->dt();
    const auto np = int64_t(pairs_.size());
    pair_force_.resize(size_t(np));
    pair_torque_i_.resize(size_t(np));
    pair_torque_j_.resize(size_t(np));
    pair_overlap_.resize(size_t(np));
    double elastic = 0;

    // --- circle-circle contacts: each pair writes only its own slot ---
    elastic += sum_over(np, np >= kParallelMin, [&](int64_t k) {
        PairState& s = pairs_[size_t(k)];
        const auto ci = size_t(s.pair.i), cj = size_t(s.pair.j);
        const auto bi = size_t(circles_.body[ci]), bj = size_t(circles_.body[cj]);
        const Vec2 d = circles_.position[cj] - circles_.position[ci];
        const double dist = d.norm();
        const double ri = circles_.radius[ci], rj = circles_.radius[cj];
        const double overlap = ri + rj - dist;
        pair_overlap_[size_t(k)] = overlap;
        if (overlap <= 0 || dist <= 0) {
            // Separated: the contact and its history end.
            s.normal = NormalHistory{};
            s.shear_force = s.rolling_moment = 0;
            pair_force_[size_t(k)] = {0, 0};
            pair_torque_i_[size_t(k)] = pair_torque_j_[size_t(k)] = 0;
            return 0.0;
        }
        const Vec2 n = d / dist, t = perp(n);
        const Vec2 xc = circles_.position[ci] + n * (ri - 0.5 * overlap);
        const Vec2 li = xc - bodies_.position[bi], lj = xc - bodies_.position[bj];
        const Vec2 vrel = (bodies_.velocity[bj] + cross(bodies_.angular_velocity[bj], lj)) -
                          (bodies_.velocity[bi] + cross(bodies_.angular_velocity[bi], li));
        const ContactModel& m = model(kind_of(s.pair.i, s.pair.j));
        const double fn = m.normal->force(overlap, s.normal);
        const double energy = m.normal->elastic_energy(overlap, s.normal);
        m.shear.update(s.shear_force, vrel.dot(t), dt, fn);
        m.rolling.update(s.rolling_moment,
                         bodies_.angular_velocity[bj] - bodies_.angular_velocity[bi], dt,
                         m.shear.stiffness(), RollingResistance::effective_radius(ri, rj), fn);
        const Vec2 f = fn * n + s.shear_force * t; // on j
        pair_force_[size_t(k)] = f;
        pair_torque_j_[size_t(k)] = cross(lj, f) + s.rolling_moment;
        pair_torque_i_[size_t(k)] = -cross(li, f) - s.rolling_moment;
        return energy;
    });

    // --- circle-wall contacts ---
    const auto nw = int64_t(wall_pairs_.size());
    wall_force_.resize(size_t(nw));
    wall_torque_.resize(size_t(nw));
    wall_overlap_.resize(size_t(nw));
    const ContactModel& wm = model(PairKind::GrainWall);
    elastic += sum_over(nw, nw >= kParallelMin, [&](int64_t k) {
        WallPairState& s = wall_pairs_[size_t(k)];
        const auto c = size_t(s.circle);
        const auto b = size_t(circles_.body[c]);
        const Wall& w = walls_[size_t(s.wall)];
        const Vec2 q = closest_on_segment(circles_.position[c], w.a, w.b);
        const Vec2 d = circles_.position[c] - q;
        const double dist = d.norm();
        const double r = circles_.radius[c];
        const double overlap = r - dist;
        wall_overlap_[size_t(k)] = overlap;
        if (overlap <= 0 || dist <= 0) {
            s.shear_force = s.rolling_moment = 0;
            wall_force_[size_t(k)] = {0, 0};
            wall_torque_[size_t(k)] = 0;
            return 0.0;
        }
        const Vec2 n = d / dist, t = perp(n);
        const Vec2 xc = circles_.position[c] - n * (r - 0.5 * overlap);
        const Vec2 l = xc - bodies_.position[b];
        const Vec2 vrel = bodies_.velocity[b] + cross(bodies_.angular_velocity[b], l) - w.velocity;
        NormalHistory none;
        const double fn = wm.normal->force(overlap, none);
        const double energy = wm.normal->elastic_energy(overlap, none);
        wm.shear.update(s.shear_force, vrel.dot(t), dt, fn);
        wm.rolling.update(s.rolling_moment, bodies_.angular_velocity[b], dt, wm.shear.stiffness(),
                          r, fn);
        const Vec2 f = fn * n + s.shear_force * t;
        wall_force_[size_t(k)] = f;
        wall_torque_[size_t(k)] = cross(l, f) + s.rolling_moment;
        return energy;
    });
    for (auto& w : walls_) {
        w.contact_force = {0, 0};
        w.contact_count = 0;
        w.contact_stiffness_sum = 0;
    }
    for (size_t k = 0; k < wall_pairs_.size(); ++k) {
        if (wall_overlap_[k] <= 0)
            continue;
        Wall& w = walls_[size_t(wall_pairs_[k].wall)];
        w.contact_force -= wall_force_[k];
        ++w.contact_count;
        w.contact_stiffness_sum += wm.normal->elastic_stiffness();
    }

    // --- parallel bonds (few: serial, in index order) ---
    const size_t nbond = bonds_.size();
    bond_force_.assign(nbond, {0, 0});
    bond_torque_a_.assign(nbond, 0);
    bond_torque_b_.assign(nbond, 0);
    for (size_t k = 0; k < nbond; ++k) {
        ParallelBond& bd = bonds_[k];
        if (bd.broken)
            continue;
        const auto ca = size_t(bd.circle_a), cb = size_t(bd.circle_b);
        const auto ba = size_t(circles_.body[ca]), bb = size_t(circles_.body[cb]);
        const Vec2 d = circles_.position[cb] - circles_.position[ca];
        const double dist = d.norm();
        if (dist <= 0)
            continue;
        const Vec2 n = d / dist, t = perp(n);
        // Bond centre: on the line of centres, split in proportion to the radii.
        const double ra = circles_.radius[ca], rb = circles_.radius[cb];
        const Vec2 xc = circles_.position[ca] + d * (ra / (ra + rb));
        const Vec2 la = xc - bodies_.position[ba], lb = xc - bodies_.position[bb];
        const Vec2 vrel = (bodies_.velocity[bb] + cross(bodies_.angular_velocity[bb], lb)) -
                          (bodies_.velocity[ba] + cross(bodies_.angular_velocity[ba], la));
        if (update_parallel_bond(bd, params_.bond, bond_sections_[k], vrel.dot(n), vrel.dot(t),
                                 bodies_.angular_velocity[bb] - bodies_.angular_velocity[ba], dt)) {
            ++broken_bonds_;
            if (bond_log_)
                bond_log_("bond " + std::to_string(k) + " between bodies " +
                          std::to_string(bodies_.id[ba]) + " and " +
                          std::to_string(bodies_.id[bb]) + " broke at t = " +
                          std::to_string(time_) + " s");
            bonds_changed_ = true;
            continue;
        }
        const Vec2 f = bd.normal_force * n + bd.shear_force * t;
        bond_force_[k] = f;
        bond_torque_b_[k] = cross(lb, f) + bd.moment;
        bond_torque_a_[k] = -cross(la, f) - bd.moment;
    }
    if (bonds_changed_) {
        const size_t nb = bodies_.size();
        bond_gather_begin_.assign(nb + 1, 0);
        for (const auto& bd : bonds_) {
            ++bond_gather_begin_[size_t(circles_.body[size_t(bd.circle_a)]) + 1];
            ++bond_gather_begin_[size_t(circles_.body[size_t(bd.circle_b)]) + 1];
        }
        std::partial_sum(bond_gather_begin_.begin(), bond_gather_begin_.end(),
                         bond_gather_begin_.begin());
        bond_gather_.resize(size_t(bond_gather_begin_[nb]));
        std::vector<int32_t> fill(bond_gather_begin_.begin(), bond_gather_begin_.end() - 1);
        for (size_t k = 0; k < bonds_.size(); ++k) {
            bond_gather_[size_t(fill[size_t(circles_.body[size_t(bonds_[k].circle_a)])]++)] = {
                int32_t(k), 0};
            bond_gather_[size_t(fill[size_t(circles_.body[size_t(bonds_[k].circle_b)])]++)] = {
                int32_t(k), 1};
        }
        bonds_changed_ = false;
    }

    // --- gather per body: fixed order, no two threads write one body ---
    const auto nb = int64_t(bodies_.size());
    if (gravity_mass_.size() != size_t(nb)) {
        // The mass gravity pulls on: the buoyant mass m - rho_L V in a liquid (bodies change
        // only by add_body / set_state, which clear this).
        gravity_mass_ = bodies_.mass;
        lightest_body_ = bodies_.mass.empty()
                             ? 0
                             : *std::min_element(bodies_.mass.begin(), bodies_.mass.end());
        smallest_radius_ = circles_.radius.empty()
                               ? 0
                               : *std::min_element(circles_.radius.begin(), circles_.radius.end());
        window_area_.assign(size_t(params_.window_friction > 0 ? nb : 0), 0.0);
        window_polar_.assign(window_area_.size(), 0.0);
        for (size_t b = 0; b < window_area_.size(); ++b) {
            std::vector<CircleShape> shape;
            for (int32_t c = bodies_.circle_begin[b]; c < bodies_.circle_begin[b + 1]; ++c)
                shape.push_back({circles_.offset[size_t(c)], circles_.radius[size_t(c)]});
            const AreaMoments m = union_moments(shape);
            window_area_[b] = m.area;
            window_polar_[b] = m.polar_about_centroid;
        }
        if (params_.liquid_density > 0)
            for (size_t b = 0; b < size_t(nb); ++b) {
                std::vector<CircleShape> shape;
                for (int32_t c = bodies_.circle_begin[b]; c < bodies_.circle_begin[b + 1]; ++c)
                    shape.push_back({circles_.offset[size_t(c)], circles_.radius[size_t(c)]});
                gravity_mass_[b] -=
                    params_.liquid_density * union_moments(shape).area * params_.thickness;
            }
    }
    force_.resize(size_t(nb));
    torque_.resize(size_t(nb));
    for_each_index(nb, nb >= kParallelMin, [&](int64_t b) {
        Vec2 f = ext_force_[size_t(b)] + gravity_mass_[size_t(b)] * params_.gravity;
        double tq = ext_torque_[size_t(b)];
        if (!window_area_.empty()) {
            const WindowFrictionForce w = window_friction(
                params_.window_friction, window_area_[size_t(b)], window_polar_[size_t(b)],
                bodies_.velocity[size_t(b)], bodies_.angular_velocity[size_t(b)]);
            f += w.force;
            tq += w.torque;
        }
        for (int32_t g = gather_begin_[size_t(b)]; g < gather_begin_[size_t(b) + 1]; ++g) {
            const Ref r = gather_pairs_[size_t(g)];
            if (r.side == 1) {
                f += pair_force_[size_t(r.slot)];
                tq += pair_torque_j_[size_t(r.slot)];
            } else {
                f -= pair_force_[size_t(r.slot)];
                tq += pair_torque_i_[size_t(r.slot)];
            }
        }
        for (int32_t g = wall_gather_begin_[size_t(b)]; g < wall_gather_begin_[size_t(b) + 1]; ++g) {
            f += wall_force_[size_t(wall_gather_[size_t(g)])];
            tq += wall_torque_[size_t(wall_gather_[size_t(g)])];
        }
        if (!bond_gather_begin_.empty())
            for (int32_t g = bond_gather_begin_[size_t(b)]; g < bond_gather_begin_[size_t(b) + 1];
                 ++g) {
                const Ref r = bond_gather_[size_t(g)];
                if (r.side == 1) {
                    f += bond_force_[size_t(r.slot)];
                    tq += bond_torque_b_[size_t(r.slot)];
                } else {
                    f -= bond_force_[size_t(r.slot)];
                    tq += bond_torque_a_[size_t(r.slot)];
                }
            }
        force_[size_t(b)] = f;
        torque_[size_t(b)] = tq;
    });

    // --- membrane constraint (Fig. 1h-i) ---
    Vec2 membrane_velocity{0, 0};
    if (params_.membrane_relative && !membrane_.empty()) {
        for (const int32_t b : membrane_)
            membrane_velocity += bodies_.velocity[size_t(b)];
        membrane_velocity /= double(membrane_.size());
    }
    membrane_reaction_ = apply_membrane_constraint(membrane_, bodies_, params_.membrane_force,
                                                   force_, membrane_velocity);
    energy_.elastic = elastic;
}

void Simulation::integrate() {
    const double dt = this->dt();
    energy_.kinetic = central_difference_step(bodies_, force_, torque_, dt, params_.local_damping);
    for (auto& wall : walls_) {
        wall.a += wall.velocity * dt;
        wall.b += wall.velocity * dt;
    }
    update_servo_velocities(walls_, dt);
}

namespace {
// Blow-up guard. The explicit scheme is stable only below the critical timestep; past it the
// motion grows without bound: bodies jump through each other, then the state turns to inf/NaN.
// Every step: the kinetic energy (summed by the integrator anyway) must be finite. Every
// `scan_every` steps, and whenever that fails: no body may move more than half its smallest
// circle's radius in one step (contacts are no longer resolved). The failure names the quantity,
// the body, where and when; the state stays as it was, so nothing bad is written after it.
constexpr int64_t scan_every = 1;

void check_motion(const Bodies& B, const Circles& C, double kinetic, double dt, int64_t step,
                  double time, double lightest_body, double smallest_radius) {
    if (std::isfinite(kinetic) && step % scan_every != 0)
        return;
    // No body is faster than sqrt(2 E_kin / m_min): when even that moves less than half the
    // smallest circle in a step, every body passes and the per-body scan is not needed (it would
    // be a serial pass over all bodies every step).
    if (std::isfinite(kinetic) && lightest_body > 0 &&
        2.0 * kinetic / lightest_body * dt * dt <= 0.25 * smallest_radius * smallest_radius)
        return;
    for (size_t b = 0; b < B.size(); ++b) {
        const Vec2 v = B.velocity[b], x = B.position[b];
        double r_min = std::numeric_limits<double>::infinity();
        for (int32_t c = B.circle_begin[b]; c < B.circle_begin[b + 1]; ++c)
            r_min = std::min(r_min, C.radius[size_t(c)]);
        const double jump = v.norm() * dt;
        const bool finite = std::isfinite(v.x()) && std::isfinite(v.y()) &&
                            std::isfinite(x.x()) && std::isfinite(x.y()) &&
                            std::isfinite(B.angular_velocity[b]);
        if (finite && !(jump > 0.5 * r_min))
            continue;
        char msg[640];
        std::snprintf(msg, sizeof msg,
                      "DEM stopped at step %lld (t = %.6g s): body %zu (id %lld) at (%.6g, %.6g) m "
                      "has velocity (%.6g, %.6g) m/s, angular velocity %.6g rad/s; %s (dt = %.6g s). "
                      "The motion is unstable: reduce dem.dt (or set dem.dt = 0 for "
                      "dem.dt_safety times the critical timestep)",
                      static_cast<long long>(step), time, b, static_cast<long long>(B.id[b]),
                      x.x(), x.y(), v.x(), v.y(), B.angular_velocity[b],
                      finite ? ("|v| dt = " + std::to_string(jump) +
                                " m, more than half its smallest circle radius " +
                                std::to_string(r_min) + " m in one step")
                                   .c_str()
                             : "not a finite number",
                      dt);
        throw RuntimeFailure(msg);
    }
}
} // namespace

void Simulation::step() {
    update_circle_positions();
    if (needs_rebuild())
        rebuild();
    compute_forces();
    membrane_impulse_ += membrane_reaction_ * dt();
    integrate();
    time_ += dt();
    ++step_;
    check_motion(bodies_, circles_, energy_.kinetic, dt(), step_, time_, lightest_body_,
                 smallest_radius_);
}

void Simulation::advance(int64_t n) {
    for (int64_t k = 0; k < n; ++k)
        step();
    update_circle_positions();
}

double Simulation::max_speed() const {
    double v = 0;
    for (const auto& u : bodies_.velocity)
        v = std::max(v, u.squaredNorm());
    return std::sqrt(v);
}

std::vector<ContactView> Simulation::contacts() const {
    std::vector<ContactView> out;
    for (size_t k = 0; k < pairs_.size() && k < pair_overlap_.size(); ++k) {
        if (pair_overlap_[k] <= 0)
            continue;
        const auto ci = size_t(pairs_[k].pair.i), cj = size_t(pairs_[k].pair.j);
        const Vec2 d = circles_.position[cj] - circles_.position[ci];
        const Vec2 n = d.normalized();
        ContactView v{pairs_[k].pair.i, pairs_[k].pair.j,
                      circles_.position[ci] + n * (circles_.radius[ci] - 0.5 * pair_overlap_[k]),
                      n, pair_force_[k], pair_overlap_[k], pairs_[k].normal.residual_overlap,
                      false};
        out.push_back(v);
    }
    for (size_t k = 0; k < wall_pairs_.size() && k < wall_overlap_.size(); ++k) {
        if (wall_overlap_[k] <= 0)
            continue;
        const auto c = size_t(wall_pairs_[k].circle);
        const Wall& w = walls_[size_t(wall_pairs_[k].wall)];
        const Vec2 q = closest_on_segment(circles_.position[c], w.a, w.b);
        const Vec2 n = (circles_.position[c] - q).normalized();
        out.push_back({-1 - wall_pairs_[k].wall, int32_t(c), q, n, wall_force_[k],
                       wall_overlap_[k], 0, false});
    }
    for (size_t k = 0; k < bonds_.size() && k < bond_force_.size(); ++k) {
        if (bonds_[k].broken)
            continue;
        const auto ca = size_t(bonds_[k].circle_a), cb = size_t(bonds_[k].circle_b);
        const Vec2 d = circles_.position[cb] - circles_.position[ca];
        const double ra = circles_.radius[ca], rb = circles_.radius[cb];
        out.push_back({bonds_[k].circle_a, bonds_[k].circle_b,
                       circles_.position[ca] + d * (ra / (ra + rb)), d.normalized(),
                       bond_force_[k], ra + rb - d.norm(), 0, true});
    }
    return out;
}

std::vector<PairState> Simulation::pair_states() const {
    std::vector<PairState> out;
    // Restored but not yet merged into the neighbour list (no step since restore()): those.
    const auto& source = pending_pairs_.empty() ? pairs_ : pending_pairs_;
    for (const auto& s : source)
        if (s.normal.residual_overlap != 0 || s.shear_force != 0 || s.rolling_moment != 0)
            out.push_back(s);
    return out;
}

std::vector<WallPairState> Simulation::wall_pair_states() const {
    std::vector<WallPairState> out;
    // As pair_states(): restored but not yet merged (no step since restore()): those. A snapshot
    // written then had lost every wall contact's shear and rolling history.
    const auto& source = pending_wall_pairs_.empty() ? wall_pairs_ : pending_wall_pairs_;
    for (const auto& s : source)
        if (s.shear_force != 0 || s.rolling_moment != 0)
            out.push_back(s);
    return out;
}

namespace {
// A state from outside (a snapshot, a restart) must be consistent before any loop indexes with it.
void check_state(const Bodies& b, const Circles& c) {
    const size_t n = b.size(), m = c.size();
    auto fail = [](const std::string& what) { throw InputError("DEM state: " + what); };
    if (b.id.size() != n || b.angle.size() != n || b.velocity.size() != n ||
        b.angular_velocity.size() != n || b.mass.size() != n || b.inertia.size() != n ||
        b.group.size() != n || b.circle_begin.size() != n + 1)
        fail("the body arrays disagree in length");
    if (c.offset.size() != m || c.radius.size() != m || (!c.position.empty() && c.position.size() != m))
        fail("the circle arrays disagree in length");
    if (b.circle_begin[0] != 0 || size_t(b.circle_begin[n]) != m)
        fail("circle_begin must run from 0 to the number of circles");
    for (size_t k = 0; k < n; ++k) {
        const std::string body = "body " + std::to_string(k) + " ";
        if (b.circle_begin[k + 1] <= b.circle_begin[k])
            fail(body + "has no circles (circle_begin must increase)");
        if (!(b.mass[k] > 0) || !std::isfinite(b.mass[k]))
            fail(body + "has mass " + std::to_string(b.mass[k]) + " kg (must be finite, > 0)");
        if (!(b.inertia[k] > 0) || !std::isfinite(b.inertia[k]))
            fail(body + "has inertia " + std::to_string(b.inertia[k]) + " kg m^2 (must be > 0)");
        const bool finite = std::isfinite(b.position[k].x()) && std::isfinite(b.position[k].y()) &&
                            std::isfinite(b.velocity[k].x()) && std::isfinite(b.velocity[k].y()) &&
                            std::isfinite(b.angle[k]) && std::isfinite(b.angular_velocity[k]);
        if (!finite)
            fail(body + "has a position, velocity or angle that is not a finite number");
        if (uint8_t(b.group[k]) > uint8_t(BodyGroup::Membrane))
            fail(body + "has group code " + std::to_string(int(b.group[k])) + " (0 grain, 1 membrane)");
        for (int32_t i = b.circle_begin[k]; i < b.circle_begin[k + 1]; ++i)
            if (c.body[size_t(i)] != int32_t(k))
                fail("circle " + std::to_string(i) + " belongs to body " +
                     std::to_string(c.body[size_t(i)]) + ", circle_begin says " + std::to_string(k));
    }
    for (size_t i = 0; i < m; ++i)
        if (!(c.radius[i] > 0) || !std::isfinite(c.radius[i]))
            fail("circle " + std::to_string(i) + " has radius " + std::to_string(c.radius[i]) +
                 " m (must be finite, > 0)");
}
} // namespace

void Simulation::set_state(Bodies b, Circles c) {
    check_state(b, c);
    bodies_ = std::move(b);
    circles_ = std::move(c);
    ext_force_.assign(bodies_.size(), {0, 0});
    ext_torque_.assign(bodies_.size(), 0);
    gravity_mass_.clear();
    critical_dt_ = 0;
    need_rebuild_ = true;
    bonds_changed_ = true;
}

void Simulation::restore(double time, int64_t step, std::vector<PairState> pairs,
                         std::vector<WallPairState> wall_pairs) {
    if (!std::isfinite(time) || step < 0)
        throw InputError("DEM restart: time " + std::to_string(time) + " s, step " +
                         std::to_string(step) + " (time must be finite, step >= 0)");
    for (const auto& p : pairs)
        if (p.pair.i < 0 || p.pair.j < 0 || size_t(p.pair.i) >= circles_.size() ||
            size_t(p.pair.j) >= circles_.size())
            throw InputError("DEM restart: contact history names circles " +
                             std::to_string(p.pair.i) + ", " + std::to_string(p.pair.j) + " of " +
                             std::to_string(circles_.size()));
    for (const auto& w : wall_pairs)
        if (w.circle < 0 || w.wall < 0 || size_t(w.circle) >= circles_.size() ||
            size_t(w.wall) >= walls_.size())
            throw InputError("DEM restart: wall contact history names circle " +
                             std::to_string(w.circle) + ", wall " + std::to_string(w.wall));
    time_ = time;
    step_ = step;
    std::sort(pairs.begin(), pairs.end(),
              [](const PairState& a, const PairState& b) { return a.pair.key() < b.pair.key(); });
    std::sort(wall_pairs.begin(), wall_pairs.end(),
              [](const WallPairState& a, const WallPairState& b) { return a.key() < b.key(); });
    pending_pairs_ = std::move(pairs);
    pending_wall_pairs_ = std::move(wall_pairs);
    pairs_.clear();
    wall_pairs_.clear();
    need_rebuild_ = true;
    bonds_changed_ = true;
    critical_dt_ = 0;
    bond_sections_.clear();
    for (const auto& b : bonds_)
        bond_sections_.push_back(bond_section(params_.bond, circles_.radius[size_t(b.circle_a)],
                                              circles_.radius[size_t(b.circle_b)], kBondThickness));
}

} // namespace mush::dem

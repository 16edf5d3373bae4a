#include "lbm/solver.hpp"

#include "common/error.hpp"
#include "common/index_loops.hpp"
#include "lbm/boundaries/outflow.hpp"
#include "lbm/boundaries/periodic.hpp"
#include "lbm/boundaries/zou_he.hpp"
#include "lbm/boundaries/zou_he_north_south.hpp"
#include "lbm/forcing/hele_shaw.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <sstream>

namespace mush::lbm {

using exchange::carries_liquid;
using exchange::NodeKind;

namespace {
constexpr uint8_t kOpenGhost = 255; // outflow ghost: neither liquid nor wall
constexpr size_t kParallelThreshold = 20000; // active nodes below which a step runs serially

bool is_wall_kind(uint8_t k) {
    return k == static_cast<uint8_t>(NodeKind::SolidZone) ||
           k == static_cast<uint8_t>(NodeKind::FixedWall) ||
           k == static_cast<uint8_t>(NodeKind::MovingWall);
}
const char* edge_name(int e) {
    static const char* names[] = {"west", "east", "south", "north"};
    return names[e];
}
} // namespace

CollisionModel parse_collision(const std::string& n) {
    if (n == "bgk")
        return CollisionModel::BGK;
    if (n == "trt")
        return CollisionModel::TRT;
    if (n == "mrt")
        return CollisionModel::MRT;
    throw InputError("LBM collision '" + n + "' unknown; expected bgk, trt or mrt");
}
PsmWeighting parse_psm_weighting(const std::string& n) {
    if (n == "noble-torczynski")
        return PsmWeighting::NobleTorczynski;
    if (n == "eps")
        return PsmWeighting::SolidFraction;
    throw InputError("PSM weighting '" + n + "' unknown; expected noble-torczynski or eps");
}
SolidOperator parse_solid_operator(const std::string& n) {
    if (n == "original")
        return SolidOperator::Original;
    if (n == "superposition")
        return SolidOperator::Superposition;
    if (n == "modified")
        return SolidOperator::Modified;
    throw InputError("PSM solid operator '" + n +
                     "' unknown; expected original, superposition or modified");
}
Edge parse_edge(const std::string& n) {
    if (n == "wall")
        return Edge::Wall;
    if (n == "periodic")
        return Edge::Periodic;
    if (n == "outflow")
        return Edge::Outflow;
    if (n == "zou-he-pressure")
        return Edge::ZouHePressure;
    if (n == "zou-he-velocity")
        return Edge::ZouHeVelocity;
    throw InputError("LBM edge '" + n +
                     "' unknown; expected wall, periodic, outflow, zou-he-pressure or "
                     "zou-he-velocity");
}

Solver::Solver(SolverParameters p) : p_(std::move(p)) {
    if (p_.nx < 2 || p_.ny < 2 || p_.nx > 100000 || p_.ny > 100000)
        throw InputError("LBM lattice " + std::to_string(p_.nx) + " x " + std::to_string(p_.ny) +
                         " nodes: each side must be 2 to 100000");
    if (static_cast<double>(p_.nx + 2) * static_cast<double>(p_.ny + 2) > 4.0e9)
        throw InputError("LBM lattice too large for 32-bit node indices");
    units_ = Units::from_physical(p_.dx, p_.dt, p_.rho0, p_.viscosity, p_.thickness);
    for (int axis = 0; axis < 2; ++axis) {
        const bool a = p_.edges[2 * axis] == Edge::Periodic;
        const bool b = p_.edges[2 * axis + 1] == Edge::Periodic;
        if (a != b)
            throw InputError(std::string("LBM edges: ") + edge_name(2 * axis) + " and " +
                             edge_name(2 * axis + 1) + " must both be periodic or neither");
    }
    // Two Zou-He edges that meet would both write the corner ghost their corner node pulls
    // from, so neither condition would hold at that node: refused rather than run wrong.
    const auto zou_he = [&](int e) {
        return p_.edges[e] == Edge::ZouHePressure || p_.edges[e] == Edge::ZouHeVelocity;
    };
    for (int a = 0; a < 2; ++a)
        for (int b = 2; b < 4; ++b)
            if (zou_he(a) && zou_he(b))
                throw InputError(std::string("LBM edges: lbm.edge_") + edge_name(a) +
                                 " and lbm.edge_" + edge_name(b) +
                                 " are both Zou-He edges and meet at a corner, whose node both "
                                 "would prescribe; make one of them a wall, an outflow or "
                                 "periodic (Zou-He edges on opposite sides are fine)");
    if (p_.collision == CollisionModel::MRT)
        for (auto [name, s] : {std::pair{"lbm.mrt_s_e", p_.mrt_s_e}, {"lbm.mrt_s_eps", p_.mrt_s_eps}})
            if (!(s > 0 && s < 2))
                throw InputError(std::string(name) + " = " + std::to_string(s) +
                                 ": an MRT relaxation rate must lie in (0, 2)");
    if (p_.collision != CollisionModel::BGK && !(p_.trt_magic > 0))
        throw InputError("TRT magic parameter must be positive, got " +
                         std::to_string(p_.trt_magic));
    // Zou-He edge values: a pressure change that would make the density negative, a speed of
    // the lattice's own (or beyond: the velocity edge divides by 1 - u), or NaN would run and
    // give NaN populations.
    for (int e = 0; e < 4; ++e) {
        const double v = p_.edge_value[e];
        const std::string key = std::string("lbm.edge_") + edge_name(e) + "_value";
        if (p_.edges[e] == Edge::ZouHePressure &&
            !(std::isfinite(v) && 1.0 + v / units_.pressure_scale() > 0))
            throw InputError(
                key + " = " + std::to_string(v) +
                " Pa: a Zou-He pressure change must be finite and above -rho0 c_s^2 = " +
                std::to_string(-units_.pressure_scale()) + " Pa");
        if (p_.edges[e] == Edge::ZouHeVelocity &&
            !(std::isfinite(v) && std::abs(v / units_.velocity_scale()) < 1.0 / std::sqrt(3.0)))
            throw InputError(key + " = " + std::to_string(v) +
                             " m/s: a Zou-He velocity must be finite and below the lattice's "
                             "speed of sound c_s = " +
                             std::to_string(units_.velocity_scale() / std::sqrt(3.0)) + " m/s");
    }
    lat_ = Lattice(p_.nx, p_.ny);
    // MUSH_LBM_NO_AVX2 runs the baseline build, MUSH_LBM_NO_AVX512 at most the AVX2 one (tests
    // compare them bit for bit)
    use_avx2_ = cpu_has_avx2() && std::getenv("MUSH_LBM_NO_AVX2") == nullptr;
    use_avx512_ = use_avx2_ && cpu_has_avx512() && std::getenv("MUSH_LBM_NO_AVX512") == nullptr;
    const size_t n = nodes();
    kind_.assign(n, static_cast<uint8_t>(NodeKind::Liquid));
    eps_.assign(n, 0.0);
    us_x_.assign(n, 0.0);
    us_y_.assign(n, 0.0);
    weight_b_.assign(n, 0.0);
    force_x_.assign(n, 0.0);
    force_y_.assign(n, 0.0);
    set_body_acceleration(p_.body_acceleration[0], p_.body_acceleration[1]);
    if (!(p_.hele_shaw_gap >= 0) || !std::isfinite(p_.hele_shaw_gap))
        throw InputError("lbm.hele_shaw_gap must be >= 0 m (0: no wall friction), got " +
                         std::to_string(p_.hele_shaw_gap));
    hele_shaw_rate_ =
        hele_shaw::lattice_rate(units_.kinematic_viscosity(), units_.dt, p_.hele_shaw_gap);
    if (hele_shaw_rate_ > 0)
        hele_shaw_phi_b_.assign(n, hele_shaw::step_factor(hele_shaw_rate_));
    rebuild();
    initialise_uniform(p_.rho0, 0.0, 0.0);
}

void Solver::warn(const std::string& msg) const {
    if (p_.warn)
        p_.warn(msg);
    else
        std::fprintf(stderr, "mush-lbm: %s\n", msg.c_str());
}

void Solver::set_wall_fraction(std::function<double(size_t, size_t, int)> q) {
    wall_fraction_ = std::move(q);
    topology_dirty_ = true;
    rebuild();
}

void Solver::set_body_acceleration(double ax, double ay) {
    if (!std::isfinite(ax) || !std::isfinite(ay))
        throw InputError("LBM body acceleration must be finite");
    gx_ = ax / units_.acceleration_scale();
    gy_ = ay / units_.acceleration_scale();
}

bool Solver::is_liquid(size_t node) const { return carries_liquid(kind_[node]); }

std::vector<NodeKind> Solver::node_kind() const {
    std::vector<NodeKind> k(kind_.size());
    for (size_t i = 0; i < k.size(); ++i)
        k[i] = static_cast<NodeKind>(kind_[i]);
    return k;
}

void Solver::set_solid(std::span<const double> eps, std::span<const double> us) {
    const size_t n = nodes();
    if (eps.size() != n || us.size() != 2 * n)
        throw InputError("LBM set_solid: solid_fraction has " + std::to_string(eps.size()) +
                         " values and solid_velocity " + std::to_string(us.size()) +
                         "; expected " + std::to_string(n) + " and " + std::to_string(2 * n) +
                         " (ny*nx, ny*nx*2)");
    const double vs = units_.velocity_scale();
    // One parallel pass that copies and checks; the (rare) bad value is located by a serial
    // rescan, so that the message names the first bad node whatever the thread count.
    double v2max = 0;
    bool bad = false;
    const long count = static_cast<long>(n);
    const auto copy = [&](long i, double& v2, bool& b) {
        const double e = eps[i], ux = us[2 * i], uy = us[2 * i + 1];
        b = b || !(e >= 0.0 && e <= 1.0) || !std::isfinite(ux) || !std::isfinite(uy);
        eps_[i] = e;
        us_x_[i] = ux / vs;
        us_y_[i] = uy / vs;
        v2 = std::max(v2, ux * ux + uy * uy);
    };
    if (fork_team(n > kParallelThreshold)) {
#pragma omp parallel for schedule(static) reduction(max : v2max) reduction(|| : bad)
        for (long i = 0; i < count; ++i)
            copy(i, v2max, bad);
    } else {
        for (long i = 0; i < count; ++i)
            copy(i, v2max, bad);
    }
    for (size_t i = 0; bad && i < n; ++i) {
        if (!(eps[i] >= 0.0 && eps[i] <= 1.0)) {
            std::ostringstream os;
            os << "LBM set_solid: solid_fraction " << eps[i] << " at node (" << i % p_.nx << ", "
               << i / p_.nx << ") is outside [0, 1]";
            throw InputError(os.str());
        }
        if (!std::isfinite(us[2 * i]) || !std::isfinite(us[2 * i + 1])) {
            std::ostringstream os;
            os << "LBM set_solid: solid_velocity at node (" << i % p_.nx << ", " << i / p_.nx
               << ") is not finite";
            throw InputError(os.str());
        }
    }
    const double vmax = std::sqrt(v2max);
    if (!mach_warned_) {
        const std::string w = units_.mach_warning(vmax, "solid/wall");
        if (!w.empty()) {
            warn(w);
            mach_warned_ = true;
        }
    }
    rebuild();
}

void Solver::set_node_kind(std::span<const NodeKind> kinds) {
    const size_t n = nodes();
    if (kinds.size() != n)
        throw InputError("LBM set_node_kind: " + std::to_string(kinds.size()) +
                         " kinds, expected ny*nx = " + std::to_string(n));
    // Called every coupling step with kinds that rarely change: one vectorisable pass checks
    // the codes and compares; a bad code is then located for the message.
    int kmax = 0;
    bool changed = false;
    for (size_t i = 0; i < n; ++i) {
        const auto k = static_cast<uint8_t>(kinds[i]);
        kmax = std::max(kmax, static_cast<int>(k));
        changed |= k != kind_[i];
    }
    for (size_t i = 0; kmax >= exchange::node_kind_count && i < n; ++i) {
        const auto k = static_cast<uint8_t>(kinds[i]);
        if (k >= exchange::node_kind_count)
            throw InputError("LBM set_node_kind: code " + std::to_string(k) + " at node (" +
                             std::to_string(i % p_.nx) + ", " + std::to_string(i / p_.nx) +
                             ") is not a NodeKind (0-4)");
    }
    if (!changed)
        return; // the same kinds: nothing converts, the last rebuild holds
    std::vector<uint8_t> old = kind_;
    // The wall links and padded kinds change only when a node enters or leaves the walls and
    // the solid zone; grains moving over the liquid flip nodes between Liquid and
    // PartiallySaturated nearly every coupling step, and that only reclassifies (rebuild()).
    bool walls_changed = false;
    for (size_t i = 0; i < n; ++i) {
        const auto k = static_cast<uint8_t>(kinds[i]);
        walls_changed |= k != old[i] && !(carries_liquid(k) && carries_liquid(old[i]));
        kind_[i] = k;
    }
    topology_dirty_ = topology_dirty_ || walls_changed;
    if (!walls_changed) {
        rebuild(); // no node turned liquid or stopped being liquid: nothing to convert
        return;
    }
    // A node that turns liquid, or stops being liquid, because a wall at rest (the solid zone
    // behind a moving membrane, a fixed wall) moved over it: its liquid mass must neither appear
    // nor vanish, or a closed sample that dilates would draw liquid from nowhere and show no
    // suction (the paper's Eq. 13 pressure follows the volumetric strain). Moving walls (the
    // push plate) are left out: their bounce-back already pushes the swept liquid into the
    // neighbours. Before the first step the kinds are set-up, not motion.
    const bool conserve = p_.conserve_mass_on_conversion && step_ > 0;
    auto at_rest_wall = [](uint8_t k) {
        return k == static_cast<uint8_t>(NodeKind::SolidZone) ||
               k == static_cast<uint8_t>(NodeKind::FixedWall);
    };
    auto node_density = [&](long x, long y) {
        double r = 1.0;
        for (int k = 0; k < d2q9::q; ++k)
            r += lat_.f[k][lat_.at(x, y)];
        return r;
    };
    double mass_change = 0; // lattice density units, summed over converted nodes
    if (conserve)
        for (size_t i = 0; i < n; ++i)
            if (carries_liquid(old[i]) && at_rest_wall(kind_[i]))
                mass_change -= node_density(static_cast<long>(i % p_.nx),
                                            static_cast<long>(i / p_.nx));
    // Nodes that become liquid need populations: equilibrium at the neighbours' mean density.
    for (size_t i = 0; i < n; ++i) {
        if (carries_liquid(old[i]) || !carries_liquid(kind_[i]))
            continue;
        const long x = static_cast<long>(i % p_.nx), y = static_cast<long>(i / p_.nx);
        double sum = 0;
        int count = 0;
        for (int d = 1; d < d2q9::q; ++d) {
            const long xn = x + d2q9::cx[d], yn = y + d2q9::cy[d];
            if (xn < 0 || yn < 0 || xn >= static_cast<long>(p_.nx) ||
                yn >= static_cast<long>(p_.ny))
                continue;
            const size_t j = static_cast<size_t>(yn) * p_.nx + static_cast<size_t>(xn);
            if (!carries_liquid(old[j]))
                continue;
            sum += node_density(xn, yn);
            ++count;
        }
        const double rho = count ? sum / count : 1.0;
        double heq[d2q9::q];
        d2q9::equilibrium_deviation(rho - 1.0, p_.incompressible ? 1.0 : rho, us_x_[i], us_y_[i],
                                    heq);
        for (int k = 0; k < d2q9::q; ++k)
            lat_.f[k][lat_.at(x, y)] = heq[k];
        if (conserve && at_rest_wall(old[i]))
            mass_change += rho;
    }
    // The difference is taken from (or given to) all liquid nodes alike: the sound crossing
    // time of a sample is far below the time between conversions, so the pressure a closed
    // sample's volume change sets is uniform by the time it matters.
    if (conserve && mass_change != 0) {
        size_t liquid = 0;
        for (size_t i = 0; i < n; ++i)
            liquid += carries_liquid(kind_[i]) ? 1 : 0;
        if (liquid > 0) {
            const double delta = -mass_change / static_cast<double>(liquid);
            for (size_t i = 0; i < n; ++i) {
                if (!carries_liquid(kind_[i]))
                    continue;
                const size_t at = lat_.at(static_cast<long>(i % p_.nx), static_cast<long>(i / p_.nx));
                for (int k = 0; k < d2q9::q; ++k)
                    lat_.f[k][at] += d2q9::w[k] * delta;
            }
        }
    }
    rebuild();
}

void Solver::initialise_uniform(double density, double ux, double uy) {
    std::vector<double> r(nodes(), density), u(2 * nodes());
    for (size_t i = 0; i < nodes(); ++i) {
        u[2 * i] = ux;
        u[2 * i + 1] = uy;
    }
    initialise(r, u);
}

void Solver::initialise(std::span<const double> density, std::span<const double> velocity) {
    const size_t n = nodes();
    if (density.size() != n || velocity.size() != 2 * n)
        throw InputError("LBM initialise: expected ny*nx densities and ny*nx*2 velocities");
    const double vs = units_.velocity_scale();
    double vmax = 0;
    for (size_t i = 0; i < n; ++i) {
        const double rho = density[i] / p_.rho0;
        if (!(rho > 0) || !std::isfinite(rho))
            throw InputError("LBM initialise: density must be positive and finite");
        const double ux = velocity[2 * i] / vs, uy = velocity[2 * i + 1] / vs;
        // std::max(v, NaN) is v: a NaN velocity would pass the Mach check below unseen.
        if (!(std::isfinite(ux) && std::isfinite(uy)) || std::hypot(ux, uy) >= 1.0)
            throw InputError("LBM initialise: the velocity at node " + std::to_string(i) + " (" +
                             std::to_string(velocity[2 * i]) + ", " +
                             std::to_string(velocity[2 * i + 1]) +
                             ") m/s must be finite and below one lattice spacing per step (" +
                             std::to_string(vs) + " m/s)");
        vmax = std::max(vmax, std::hypot(velocity[2 * i], velocity[2 * i + 1]));
        double heq[d2q9::q];
        d2q9::equilibrium_deviation(rho - 1.0, p_.incompressible ? 1.0 : rho, ux, uy, heq);
        const size_t p = lat_.at(static_cast<long>(i % p_.nx), static_cast<long>(i / p_.nx));
        for (int k = 0; k < d2q9::q; ++k)
            lat_.f[k][p] = lat_.f_new[k][p] = heq[k];
    }
    const std::string w = units_.mach_warning(vmax, "initial liquid");
    if (!w.empty())
        warn(w);
    step_ = 0;
    prepare();
}

void Solver::rebuild() {
    const long nx = static_cast<long>(p_.nx), ny = static_cast<long>(p_.ny);
    const auto wall = static_cast<uint8_t>(NodeKind::FixedWall);
    // Interior node and, for ghosts, its resolution: image node (periodic), open (outflow), wall.
    auto resolve = [&](long x, long y, long& ix, long& iy) -> int {
        int state = 0; // 0 image, 1 open, 2 wall
        ix = x;
        iy = y;
        auto axis = [&](long& c, long n, Edge lo, Edge hi) {
            if (c >= 0 && c < n)
                return;
            const Edge e = c < 0 ? lo : hi;
            if (e == Edge::Periodic)
                c = (c + n) % n;
            else if (e == Edge::Outflow) {
                c = std::clamp(c, 0L, n - 1);
                state = std::max(state, 1);
            } else {
                c = std::clamp(c, 0L, n - 1);
                state = 2;
            }
        };
        axis(ix, nx, p_.edges[0], p_.edges[1]);
        axis(iy, ny, p_.edges[2], p_.edges[3]);
        return state;
    };
    if (topology_dirty_) {
        kind_pad_.assign(lat_.padded, wall);
        for (long y = -1; y <= ny; ++y)
            for (long x = -1; x <= nx; ++x) {
                long ix, iy;
                const int state = resolve(x, y, ix, iy);
                uint8_t k = kind_[static_cast<size_t>(iy * nx + ix)];
                if (state == 2)
                    k = wall;
                else if (state == 1 && carries_liquid(k))
                    k = kOpenGhost;
                // (an outlet ghost beside a node that carries no liquid, a wall row inside the
                // lattice that reaches the open edge, is that node continued: a liquid node
                // pulling from it gets a bounce-back link, not the outlet's extrapolation of
                // the wall node's unused populations)
                else if (!(x >= 0 && x < nx && y >= 0 && y < ny) && carries_liquid(k))
                    k = kOpenGhost; // periodic image of a liquid node: filled by the ghost copy
                kind_pad_[lat_.at(x, y)] = k;
            }
    }

    // PSM weights and node classes (0 inactive, 1 liquid, 2 partially saturated) in parallel:
    // this runs every coupling step. Then the runs of each class, row by row, from the classes.
    const double tau = units_.tau();
    const long count = nx * ny;
    node_class_.resize(static_cast<size_t>(count));
    size_t active = 0;
    const auto classify = [&](long m, size_t& act) {
        uint8_t cls = 0;
        double b = 0.0;
        if (carries_liquid(kind_[m])) {
            ++act;
            const bool psm =
                kind_[m] == static_cast<uint8_t>(NodeKind::PartiallySaturated) || eps_[m] > 0.0;
            cls = psm ? 2 : 1;
            if (psm)
                b = psm_weight(p_.psm_weighting, eps_[m], tau);
        }
        weight_b_[m] = b;
        if (hele_shaw_rate_ > 0)
            hele_shaw_phi_b_[m] = hele_shaw::step_factor((1.0 - b) * hele_shaw_rate_);
        if (cls != 2) {
            force_x_[m] = 0.0;
            force_y_[m] = 0.0;
        }
        node_class_[m] = cls;
    };
    if (fork_team(static_cast<size_t>(count) > kParallelThreshold)) {
#pragma omp parallel for schedule(static) reduction(+ : active)
        for (long m = 0; m < count; ++m)
            classify(m, active);
    } else {
        for (long m = 0; m < count; ++m)
            classify(m, active);
    }
    active_count_ = active;
    runs_.clear();
    row_first_run_.assign(p_.ny + 1, 0);
    for (long y = 0; y < ny; ++y) {
        row_first_run_[y] = static_cast<uint32_t>(runs_.size());
        const uint8_t* cls_row = node_class_.data() + y * nx;
        uint8_t current = 0;
        for (long x = 0; x <= nx; ++x) {
            const uint8_t cls = x < nx ? cls_row[x] : 0;
            if (cls == current)
                continue;
            const auto p = static_cast<uint32_t>(lat_.at(x, y));
            if (current != 0)
                runs_.back().p1 = p;
            if (cls != 0)
                runs_.push_back({p, p, cls == 2});
            current = cls;
        }
    }
    row_first_run_[p_.ny] = static_cast<uint32_t>(runs_.size());

    if (!topology_dirty_) {
        // the same links; a moving wall's coefficient follows its (new) velocity
        for (WallLink& l : links_)
            if (l.velocity_node >= 0)
                l.velocity_coef =
                    moving_wall_coefficient(l.dir, us_x_[static_cast<size_t>(l.velocity_node)],
                                            us_y_[static_cast<size_t>(l.velocity_node)]);
        prepare();
        return;
    }
    // Bounce-back links from every liquid node to the wall nodes it pulls from.
    links_.clear();
    for (long y = 0; y < ny; ++y)
        for (long x = 0; x < nx; ++x) {
            if (!carries_liquid(kind_[static_cast<size_t>(y * nx + x)]))
                continue;
            const size_t p = lat_.at(x, y);
            for (int i = 1; i < d2q9::q; ++i) {
                const long wx = x - d2q9::cx[i], wy = y - d2q9::cy[i];
                const size_t w = lat_.at(wx, wy);
                const uint8_t k = kind_pad_[w];
                if (!is_wall_kind(k))
                    continue;
                long ix, iy;
                const int state = resolve(wx, wy, ix, iy);
                const int32_t force_node = state == 0 ? static_cast<int32_t>(iy * nx + ix) : -1;
                double coef = 0.0;
                // A moving wall continued into an outlet ghost moves as its edge node (its
                // link's force is not counted: the ghost is no node of the lattice).
                const int32_t moving = k == static_cast<uint8_t>(NodeKind::MovingWall) && state != 2
                                           ? static_cast<int32_t>(iy * nx + ix)
                                           : -1;
                if (moving >= 0)
                    coef = moving_wall_coefficient(i, us_x_[size_t(moving)], us_y_[size_t(moving)]);
                WallLink link{static_cast<uint32_t>(p), static_cast<uint32_t>(w), force_node,
                              static_cast<uint8_t>(i), coef};
                link.velocity_node = moving;
                if (wall_fraction_ && k == static_cast<uint8_t>(NodeKind::FixedWall)) {
                    // direction from the liquid node towards the wall is opposite(i)
                    const double q = wall_fraction_(static_cast<size_t>(x), static_cast<size_t>(y),
                                                    d2q9::opposite[i]);
                    const long sx = x + d2q9::cx[i], sy = y + d2q9::cy[i];
                    const bool second_ok = sx >= 0 && sy >= 0 && sx < nx && sy < ny &&
                                           carries_liquid(kind_[static_cast<size_t>(sy * nx + sx)]);
                    // CLI reads the second node at every q, Bouzidi only below 1/2; without
                    // it the link stays half-way
                    const bool cli = p_.wall_interpolation == WallInterpolation::CentralLinear;
                    if (q > 0.0 && q <= 1.0 && (second_ok || (q >= 0.5 && !cli))) {
                        link.q = q;
                        link.second = static_cast<uint32_t>(lat_.at(sx, sy));
                    }
                }
                links_.push_back(link);
            }
        }
    topology_dirty_ = false;
    prepare();
}

void Solver::prepare() {
    const bool periodic_x = p_.edges[0] == Edge::Periodic,
               periodic_y = p_.edges[2] == Edge::Periodic;
    if (periodic_x)
        copy_periodic_x(lat_);
    if (p_.edges[0] == Edge::Outflow)
        fill_outlet(lat_, Side::West, p_.incompressible, periodic_y);
    if (p_.edges[1] == Edge::Outflow)
        fill_outlet(lat_, Side::East, p_.incompressible, periodic_y);
    if (periodic_y)
        copy_periodic_y(lat_);
    if (p_.edges[2] == Edge::Outflow)
        fill_outlet(lat_, Side::South, p_.incompressible, periodic_x);
    if (p_.edges[3] == Edge::Outflow)
        fill_outlet(lat_, Side::North, p_.incompressible, periodic_x);
    apply_wall_links(lat_, links_, force_x_.data(), force_y_.data(), true,
                     p_.wall_interpolation == WallInterpolation::CentralLinear);
    for (int e = 0; e < 2; ++e) {
        const bool pressure = p_.edges[e] == Edge::ZouHePressure;
        if (!pressure && p_.edges[e] != Edge::ZouHeVelocity)
            continue;
        const double value = pressure ? 1.0 + p_.edge_value[e] / units_.pressure_scale()
                                      : p_.edge_value[e] / units_.velocity_scale();
        const size_t x = e == 0 ? 0 : p_.nx - 1;
        apply_zou_he(lat_, e == 1, pressure, value,
                     [&](long y) { return carries_liquid(kind_[static_cast<size_t>(y) * p_.nx + x]); });
    }
    for (int e = 2; e < 4; ++e) {
        const bool pressure = p_.edges[e] == Edge::ZouHePressure;
        if (!pressure && p_.edges[e] != Edge::ZouHeVelocity)
            continue;
        const double value = pressure ? 1.0 + p_.edge_value[e] / units_.pressure_scale()
                                      : p_.edge_value[e] / units_.velocity_scale();
        const size_t y = e == 2 ? 0 : p_.ny - 1;
        apply_zou_he_y(lat_, e == 3, pressure, value, [&](long x) {
            return carries_liquid(kind_[y * p_.nx + static_cast<size_t>(x)]);
        });
    }
}

void Solver::sweep() {
    SweepSetup st;
    KernelArrays& a = st.arrays;
    for (int i = 0; i < d2q9::q; ++i) {
        a.src[i] = lat_.f[i].data();
        a.dst[i] = lat_.f_new[i].data();
    }
    a.weight_b = weight_b_.data();
    a.solid_ux = us_x_.data();
    a.solid_uy = us_y_.data();
    a.force_x = force_x_.data();
    a.force_y = force_y_.data();
    a.gx = gx_;
    a.gy = gy_;
    a.hele_shaw = hele_shaw_rate_;
    a.hele_shaw_phi = hele_shaw::step_factor(hele_shaw_rate_);
    // never read without the friction (the kernel's friction branch is not compiled in)
    a.hele_shaw_phi_b = hele_shaw_rate_ > 0 ? hele_shaw_phi_b_.data() : weight_b_.data();
    a.omega = 1.0 / units_.tau();
    a.stride = static_cast<long>(lat_.stride);
    st.runs = runs_.data();
    st.row_first_run = row_first_run_.data();
    st.nx = static_cast<long>(p_.nx);
    st.ny = static_cast<long>(p_.ny);
    st.trt = p_.collision == CollisionModel::TRT;
    st.mrt = p_.collision == CollisionModel::MRT;
    st.mrt_s_e = p_.mrt_s_e;
    st.mrt_s_eps = p_.mrt_s_eps;
    st.tau = units_.tau();
    st.trt_magic = p_.trt_magic;
    st.solid_operator = p_.solid_operator;
    st.force = gx_ != 0.0 || gy_ != 0.0 || hele_shaw_rate_ > 0.0;
    st.incompressible = p_.incompressible;
    // Small lattices step in well under a millisecond: there a thread team costs more than it
    // gains (and stalls when a core is shared), so they run on one thread.
    st.parallel = active_count_ > kParallelThreshold;
    if (use_avx512_)
        sweep_avx512(st);
    else if (use_avx2_)
        sweep_avx2(st);
    else
        sweep_generic(st);
}

void Solver::step() {
    sweep();
    lat_.swap();
    ++step_;
    prepare();
}

void Solver::run(long steps) {
    for (long s = 0; s < steps; ++s)
        step();
}

void Solver::macroscopic(std::vector<double>& drho, std::vector<double>& ux,
                         std::vector<double>& uy) const {
    const size_t n = nodes();
    drho.assign(n, 0.0);
    ux.assign(n, 0.0);
    uy.assign(n, 0.0);
    const long nx = static_cast<long>(p_.nx), ny = static_cast<long>(p_.ny);
#pragma omp parallel for schedule(static) if (n > kParallelThreshold)
    for (long y = 0; y < ny; ++y)
        for (long x = 0; x < nx; ++x) {
            const size_t m = static_cast<size_t>(y * nx + x);
            if (!carries_liquid(kind_[m])) {
                if (kind_[m] == static_cast<uint8_t>(NodeKind::MovingWall)) {
                    ux[m] = us_x_[m];
                    uy[m] = us_y_[m];
                }
                continue;
            }
            // The populations the next collision will see (pulled), as in the kernel.
            const size_t p = lat_.at(x, y);
            double dr = 0, jx = 0, jy = 0;
            for (int i = 0; i < d2q9::q; ++i) {
                const double fi = lat_.f[i][p - lat_.offset(i)];
                dr += fi;
                jx += fi * d2q9::cx[i];
                jy += fi * d2q9::cy[i];
            }
            const double b = weight_b_[m];
            const double r = 1.0 + dr;
            drho[m] = dr;
            const double ru = p_.incompressible ? 1.0 : r;
            // The node's mid-step velocity: half of what the step's force gives the node,
            // (1 - B) F_l (the kernel's liquid collision shifts its own velocity by F_l / 2).
            double fx = ru * gx_, fy = ru * gy_;
            if (hele_shaw_rate_ > 0)
                hele_shaw::add_friction(hele_shaw_rate_, hele_shaw_phi_b_[m], jx, jy, fx, fy);
            ux[m] = (jx + 0.5 * (1.0 - b) * fx) / ru;
            uy[m] = (jy + 0.5 * (1.0 - b) * fy) / ru;
        }
}

void Solver::hydro_force(std::span<double> out) const {
    if (out.size() != 2 * nodes())
        throw InputError("LBM hydro_force: output must hold ny*nx*2 values");
    const double s = units_.force_scale();
    const long n = static_cast<long>(nodes());
    for_each_index(n, nodes() > kParallelThreshold, [&](int64_t m) {
        out[2 * m] = force_x_[m] * s;
        out[2 * m + 1] = force_y_[m] * s;
    });
}
std::vector<double> Solver::hydro_force() const {
    std::vector<double> v(2 * nodes());
    hydro_force(v);
    return v;
}
std::array<double, 2> Solver::total_hydro_force() const {
    double fx = 0, fy = 0;
    for (size_t m = 0; m < nodes(); ++m) {
        fx += force_x_[m];
        fy += force_y_[m];
    }
    return {fx * units_.force_scale(), fy * units_.force_scale()};
}

void Solver::density(std::span<double> out) const {
    if (out.size() != nodes())
        throw InputError("LBM density: output must hold ny*nx values");
    std::vector<double> r, ux, uy;
    macroscopic(r, ux, uy);
    for (size_t m = 0; m < nodes(); ++m)
        out[m] = (1.0 + r[m]) * p_.rho0;
}
std::vector<double> Solver::density() const {
    std::vector<double> v(nodes());
    density(v);
    return v;
}
void Solver::pressure_change(std::span<double> out) const {
    if (out.size() != nodes())
        throw InputError("LBM pressure_change: output must hold ny*nx values");
    // The density of the populations the next collision will see, as macroscopic() takes it;
    // computed on its own because a coupled run asks for it every step.
    const double ps = units_.pressure_scale();
    const long nx = static_cast<long>(p_.nx), ny = static_cast<long>(p_.ny);
    for_each_index(ny, nodes() > kParallelThreshold, [&](int64_t y) {
        for (long x = 0; x < nx; ++x) {
            const size_t m = static_cast<size_t>(y * nx + x);
            double dr = 0;
            if (carries_liquid(kind_[m])) {
                const size_t p = lat_.at(x, static_cast<long>(y));
                for (int i = 0; i < d2q9::q; ++i)
                    dr += lat_.f[i][p - lat_.offset(i)];
            }
            out[m] = dr * ps;
        }
    });
}
std::vector<double> Solver::pressure_change() const {
    std::vector<double> v(nodes());
    pressure_change(v);
    return v;
}
void Solver::velocity(std::span<double> out) const {
    if (out.size() != 2 * nodes())
        throw InputError("LBM velocity: output must hold ny*nx*2 values");
    std::vector<double> r, ux, uy;
    macroscopic(r, ux, uy);
    const double vs = units_.velocity_scale();
    for (size_t m = 0; m < nodes(); ++m) {
        out[2 * m] = ux[m] * vs;
        out[2 * m + 1] = uy[m] * vs;
    }
}
std::vector<double> Solver::velocity() const {
    std::vector<double> v(2 * nodes());
    velocity(v);
    return v;
}

double Solver::total_mass() const {
    // sum of (1 + sum_i h_i); the deviations are summed apart so that they keep their digits
    double deviation = 0;
    size_t count = 0;
    const long nx = static_cast<long>(p_.nx), ny = static_cast<long>(p_.ny);
    for (long y = 0; y < ny; ++y)
        for (long x = 0; x < nx; ++x) {
            if (!carries_liquid(kind_[static_cast<size_t>(y * nx + x)]))
                continue;
            ++count;
            const size_t p = lat_.at(x, y);
            for (int i = 0; i < d2q9::q; ++i)
                deviation += lat_.f[i][p];
        }
    return (static_cast<double>(count) + deviation) * units_.node_mass();
}

double Solver::max_speed() const {
    std::vector<double> r, ux, uy;
    macroscopic(r, ux, uy);
    double vmax = 0;
    for (size_t m = 0; m < nodes(); ++m)
        if (carries_liquid(kind_[m]))
            vmax = std::max(vmax, std::hypot(ux[m], uy[m]));
    return vmax * units_.velocity_scale();
}

void Solver::check_health() {
    const long nx = static_cast<long>(p_.nx), ny = static_cast<long>(p_.ny);
    // Every step, so one parallel pass with reductions.
    auto moments = [&](long x, long y, double& r, double& jx, double& jy) {
        const size_t p = lat_.at(x, y);
        r = 1.0;
        jx = jy = 0;
        for (int i = 0; i < d2q9::q; ++i) {
            r += lat_.f[i][p];
            jx += lat_.f[i][p] * d2q9::cx[i];
            jy += lat_.f[i][p] * d2q9::cy[i];
        }
    };
    auto healthy = [&](double r, double jx, double jy) {
        return std::isfinite(r) && std::isfinite(jx) && std::isfinite(jy) &&
               std::abs(r - 1.0) <= p_.max_density_deviation;
    };
    // The first bad node (lowest index) whatever the thread count: a min reduction.
    double u2max = 0;
    long first_bad = nx * ny;
    const auto check_row = [&](long y, double& u2, long& bad) {
        for (long x = 0; x < nx; ++x) {
            if (!carries_liquid(kind_[static_cast<size_t>(y * nx + x)]))
                continue;
            double r, jx, jy;
            moments(x, y, r, jx, jy);
            if (!healthy(r, jx, jy)) {
                bad = std::min(bad, y * nx + x);
                continue;
            }
            u2 = std::max(u2, (jx * jx + jy * jy) / (r * r));
        }
    };
    if (fork_team(nodes() > kParallelThreshold)) {
#pragma omp parallel for schedule(static) reduction(max : u2max) reduction(min : first_bad)
        for (long y = 0; y < ny; ++y)
            check_row(y, u2max, first_bad);
    } else {
        for (long y = 0; y < ny; ++y)
            check_row(y, u2max, first_bad);
    }
    if (first_bad < nx * ny) {
        const long x = first_bad % nx, y = first_bad / nx;
        double r, jx, jy;
        moments(x, y, r, jx, jy);
        std::ostringstream os;
        os.precision(6);
        os << "LBM stopped at step " << step_ << " (t = " << time() << " s): node (" << x << ", "
           << y << ") has density " << r * p_.rho0 << " kg/m^3 (" << r << " rho0), velocity ("
           << jx / r * units_.velocity_scale() << ", " << jy / r * units_.velocity_scale()
           << ") m/s";
        if (std::isfinite(r))
            os << "; |rho/rho0 - 1| exceeds " << p_.max_density_deviation
               << " (runaway: reduce dt or the driving speed)";
        else
            os << " (not a number: the lattice is unstable; check tau = " << units_.tau()
               << " and the lattice Mach number)";
        throw RuntimeFailure(os.str());
    }
    const double vmax = std::sqrt(u2max);
    if (!mach_warned_) {
        const std::string w = units_.mach_warning(vmax * units_.velocity_scale(), "liquid");
        if (!w.empty()) {
            warn(w + " (at step " + std::to_string(step_) + ")");
            mach_warned_ = true;
        }
    }
}

} // namespace mush::lbm

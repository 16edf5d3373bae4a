#include "darcy/solver.hpp"

#include "common/error.hpp"

#include "darcy/pressure_system.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

namespace mush::darcy {

using exchange::NodeKind;

namespace {
constexpr double inf = std::numeric_limits<double>::infinity();
constexpr int dx_of[4] = {-1, 1, 0, 0}; // W E S N
constexpr int dy_of[4] = {0, 0, -1, 1};
constexpr int edge_of[4] = {0, 1, 2, 3}; // the edge a direction leaves through

// Disjoint sets over node indices (pure-liquid clusters), path halving, union by size.
struct DisjointSets {
    std::vector<long> parent, size;
    explicit DisjointSets(size_t n) : parent(n), size(n, 1) {
        std::iota(parent.begin(), parent.end(), 0L);
    }
    long find(long a) {
        while (parent[a] != a) {
            parent[a] = parent[parent[a]];
            a = parent[a];
        }
        return a;
    }
    void unite(long a, long b) {
        a = find(a);
        b = find(b);
        if (a == b)
            return;
        if (size[a] < size[b])
            std::swap(a, b);
        parent[b] = a;
        size[a] += size[b];
    }
};
} // namespace

Edge parse_edge(const std::string& s) {
    if (s == "wall")
        return Edge::Wall;
    if (s == "periodic")
        return Edge::Periodic;
    if (s == "outflow")
        return Edge::Outflow;
    if (s == "zou-he-pressure" || s == "pressure")
        return Edge::Pressure;
    if (s == "zou-he-velocity" || s == "velocity")
        return Edge::Velocity;
    throw InputError("edge '" + s +
                     "' is not one of wall, periodic, outflow, zou-he-pressure, zou-he-velocity");
}

const char* edge_name(Edge e) {
    switch (e) {
    case Edge::Wall: return "wall";
    case Edge::Periodic: return "periodic";
    case Edge::Outflow: return "outflow";
    case Edge::Pressure: return "pressure";
    case Edge::Velocity: return "velocity";
    }
    return "?";
}

LinearSolver parse_linear_solver(const std::string& s) {
    if (s == "auto")
        return LinearSolver::Automatic;
    if (s == "direct")
        return LinearSolver::Direct;
    if (s == "cg")
        return LinearSolver::ConjugateGradient;
    throw InputError("darcy.linear_solver '" + s + "' is not one of auto, direct, cg");
}

Solver::Solver(Parameters p) : p_par_(std::move(p)), system_(std::make_unique<PressureSystem>()) {
    const auto& q = p_par_;
    if (q.nx < 1 || q.ny < 1)
        throw InputError("the lattice needs at least 1 x 1 nodes");
    if (!(q.dx > 0) || !(q.dt > 0) || !(q.viscosity > 0) || !(q.thickness > 0) || !(q.rho0 > 0))
        throw InputError("dx, dt, viscosity, thickness and rho0 must all be > 0");
    if (q.bulk_modulus < 0)
        throw InputError("darcy.bulk_modulus must be >= 0 Pa (0: incompressible)");
    if (q.liquid_permeability < 0)
        throw InputError("darcy.liquid_permeability must be >= 0 m^2 (0: infinite)");
    for (int axis = 0; axis < 2; ++axis)
        if ((q.edges[2 * axis] == Edge::Periodic) != (q.edges[2 * axis + 1] == Edge::Periodic))
            throw InputError(std::string(axis == 0 ? "west and east" : "south and north") +
                             " edges must both be periodic or neither");
    if (!(q.hele_shaw_gap >= 0) || !std::isfinite(q.hele_shaw_gap))
        throw InputError("lbm.hele_shaw_gap must be >= 0 m (0: no wall friction)");
    if ((q.body_acceleration[0] != 0 || q.body_acceleration[1] != 0) &&
        q.liquid_permeability == 0 && q.hele_shaw_gap == 0)
        throw InputError("a body force on a liquid with no resistance (darcy.liquid_permeability "
                         "= 0, infinite) has no steady state; give darcy.liquid_permeability in "
                         "m^2");
    const size_t n = nodes();
    kind_.assign(n, NodeKind::Liquid);
    eps_.assign(n, 0.0);
    us_.assign(2 * n, 0.0);
    p_.assign(n, 0.0);
    force_.assign(2 * n, 0.0);
    q_.assign(2 * n, 0.0);
    k_.assign(n, inf);
    was_active_.assign(n, 1);
    unknown_.assign(n, -1);
    if (q.bulk_modulus > 0) {
        storage_per_area_ = 1.0 / (q.bulk_modulus * q.dt);
    } else {
        // Incompressible: a storage 1e-12 of a node's transmissibility fixes the level of the
        // pressure in closed regions without changing a solution that exists.
        const double k_ref = q.permeability(0.5);
        storage_per_area_ = 1e-12 * k_ref / q.viscosity / (q.dx * q.dx);
    }
}

Solver::~Solver() = default;

bool Solver::is_liquid(size_t m) const {
    return exchange::carries_liquid(kind_[m]);
}

size_t Solver::active_nodes() const {
    size_t c = 0;
    for (size_t m = 0; m < nodes(); ++m)
        c += is_liquid(m);
    return c;
}

void Solver::set_node_kind(std::span<const NodeKind> kinds) {
    if (kinds.size() != nodes())
        throw RuntimeFailure("set_node_kind: " + std::to_string(kinds.size()) + " kinds for " +
                             std::to_string(nodes()) + " nodes");
    const auto at_rest_wall = [](NodeKind k) {
        return k == NodeKind::SolidZone || k == NodeKind::FixedWall;
    };
    if (joined_from_rest_.size() != nodes())
        joined_from_rest_.assign(nodes(), 0);
    // Before the first step the kinds are set-up, not motion. A moving wall (the push plate)
    // pushes its swept volume into the liquid through its own flux: left alone.
    if (p_par_.conserve_mass_on_conversion && p_par_.bulk_modulus > 0 && steps_ > 0)
        for (size_t m = 0; m < nodes(); ++m) {
            if (is_liquid(m) && at_rest_wall(kinds[m])) { // covered: its liquid goes
                const double phi =
                    std::max(1.0 - eps_[m], 1.0 - p_par_.permeability.max_solid_fraction);
                left_volume_ += phi * p_par_.dx * p_par_.dx * (1.0 + p_[m] / p_par_.bulk_modulus);
                conversions_pending_ = true;
            }
            if (!is_liquid(m) && at_rest_wall(kind_[m]) && exchange::carries_liquid(kinds[m])) {
                joined_from_rest_[m] = 1;
                conversions_pending_ = true;
            }
        }
    kind_.assign(kinds.begin(), kinds.end());
}

// The liquid the converted nodes brought or took, evened out as one pressure shift of every
// liquid node: sum over them of phi dx^2 dp / K_f equals the volume (at rho0) to be made up.
// The sound crosses a sample far faster than its membrane moves a node, so by the time it
// matters the pressure a closed sample's volume change sets is uniform (as in mush-lbm).
void Solver::even_out_conversions() {
    if (!conversions_pending_)
        return; // the usual step: no node changed sides
    conversions_pending_ = false;
    double joined_volume = 0, liquid_volume = 0;
    const double K = p_par_.bulk_modulus, a = p_par_.dx * p_par_.dx;
    for (size_t m = 0; m < nodes(); ++m) {
        if (!is_liquid(m))
            continue;
        const double phi = std::max(1.0 - eps_[m], 1.0 - p_par_.permeability.max_solid_fraction);
        liquid_volume += phi * a;
        if (joined_from_rest_[m])
            joined_volume += phi * a * (1.0 + p_[m] / K);
    }
    const double excess = joined_volume - left_volume_;
    left_volume_ = 0;
    std::fill(joined_from_rest_.begin(), joined_from_rest_.end(), 0);
    if (excess == 0 || !(liquid_volume > 0))
        return;
    const double dp = -K * excess / liquid_volume;
    for (size_t m = 0; m < nodes(); ++m)
        if (is_liquid(m))
            p_[m] += dp;
}

void Solver::set_solid(std::span<const double> eps, std::span<const double> us) {
    if (eps.size() != nodes() || us.size() != 2 * nodes())
        throw RuntimeFailure("set_solid: solid fraction / velocity sizes do not match the lattice");
    for (size_t m = 0; m < nodes(); ++m)
        if (!(eps[m] >= 0 && eps[m] <= 1))
            throw RuntimeFailure("set_solid: solid fraction " + std::to_string(eps[m]) +
                                 " at node (" + std::to_string(m % nx()) + ", " +
                                 std::to_string(m / nx()) + ") is outside [0, 1]");
    eps_.assign(eps.begin(), eps.end());
    us_.assign(us.begin(), us.end());
}

long Solver::neighbour(size_t m, int dir, Edge* edge) const {
    long x = static_cast<long>(m % nx()) + dx_of[dir];
    long y = static_cast<long>(m / nx()) + dy_of[dir];
    const long NX = static_cast<long>(nx()), NY = static_cast<long>(ny());
    if (x < 0 || x >= NX || y < 0 || y >= NY) {
        const Edge e = p_par_.edges[edge_of[dir]];
        if (e != Edge::Periodic) {
            *edge = e;
            return -1;
        }
        x = (x + NX) % NX;
        y = (y + NY) % NY;
    }
    return y * NX + x;
}

// Liquid nodes get their permeability; nodes that just joined the liquid (the membrane or the
// plate moved) start at the mean pressure of their old liquid neighbours, as the LBM's density;
// pure-liquid nodes of infinite permeability are merged into one unknown per connected region.
void Solver::number_unknowns() {
    const size_t n = nodes();
    const bool infinite_liquid = p_par_.liquid_permeability == 0;
    if (k_eps_.size() != n)
        k_eps_.assign(n, std::numeric_limits<double>::quiet_NaN());
    for (size_t m = 0; m < n; ++m) {
        if (!is_liquid(m)) {
            k_[m] = 0;
            k_eps_[m] = std::numeric_limits<double>::quiet_NaN();
            continue;
        }
        if (eps_[m] == k_eps_[m])
            continue; // unchanged solid fraction: the same permeability
        k_eps_[m] = eps_[m];
        k_[m] = eps_[m] > 0 ? p_par_.permeability(eps_[m])
                            : (infinite_liquid ? inf : p_par_.liquid_permeability);
        if (!infinite_liquid)
            k_[m] = std::min(k_[m], p_par_.liquid_permeability);
        // the cell's walls in series with the pores: 1/k_eff = 1/k + 12 / (phi h^2)
        if (p_par_.hele_shaw_gap > 0)
            k_[m] = 1.0 / (1.0 / k_[m] + hele_shaw_resistance(m));
    }
    newly_liquid_.assign(n, 0);
    for (size_t m = 0; m < n; ++m) {
        if (!is_liquid(m) || was_active_[m])
            continue;
        newly_liquid_[m] = 1;
        double sum = 0;
        int count = 0;
        for (int d = 0; d < 4; ++d) {
            Edge e;
            long j = neighbour(m, d, &e);
            if (j >= 0 && was_active_[j] && is_liquid(static_cast<size_t>(j))) {
                sum += p_[j];
                ++count;
            }
        }
        p_[m] = count ? sum / count : 0.0;
    }
    if (p_par_.conserve_mass_on_conversion && p_par_.bulk_modulus > 0)
        even_out_conversions();
    bool any_infinite = false;
    for (size_t m = 0; m < n && !any_infinite; ++m)
        any_infinite = is_liquid(m) && std::isinf(k_[m]);
    if (!any_infinite) { // one unknown per liquid node (no allocation on the usual path)
        unknowns_ = 0;
        for (size_t m = 0; m < n; ++m) {
            unknown_[m] = is_liquid(m) ? static_cast<long>(unknowns_++) : -1;
            was_active_[m] = is_liquid(m);
        }
        return;
    }
    DisjointSets sets(n);
    for (size_t m = 0; m < n; ++m) {
        if (!std::isinf(k_[m]))
            continue;
        for (int d : {1, 3}) {
            Edge e;
            long j = neighbour(m, d, &e);
            if (j >= 0 && std::isinf(k_[j]))
                sets.unite(static_cast<long>(m), j);
        }
    }
    std::fill(unknown_.begin(), unknown_.end(), -1);
    std::vector<long> root_unknown(n, -1);
    unknowns_ = 0;
    for (size_t m = 0; m < n; ++m) {
        if (!is_liquid(m))
            continue;
        if (std::isinf(k_[m])) {
            const long r = sets.find(static_cast<long>(m));
            if (root_unknown[r] < 0)
                root_unknown[r] = static_cast<long>(unknowns_++);
            unknown_[m] = root_unknown[r];
        } else {
            unknown_[m] = static_cast<long>(unknowns_++);
        }
    }
    for (size_t m = 0; m < n; ++m)
        was_active_[m] = is_liquid(m);
}

// The faces of the liquid, once per node numbering: every face between two liquid nodes (with the
// matrix slots of its coupling when the two belong to different unknowns) and every face of a
// liquid node towards a non-liquid node or a non-periodic edge.
void Solver::build_faces() {
    const size_t n = nodes();
    faces_.clear();
    boundary_faces_.clear();
    std::vector<std::pair<long, long>> pairs;
    for (size_t m = 0; m < n; ++m) {
        if (unknown_[m] < 0)
            continue;
        for (int d = 0; d < 4; ++d) {
            Edge e = Edge::Wall;
            const long j = neighbour(m, d, &e);
            if (j >= 0 && unknown_[static_cast<size_t>(j)] >= 0) {
                if (d == 0 || d == 2)
                    continue; // each interior face once, from its west/south node
                const long u = unknown_[m], v = unknown_[static_cast<size_t>(j)];
                faces_.push_back({m, static_cast<size_t>(j), d, u == v ? -1 : long(pairs.size())});
                if (u != v)
                    pairs.emplace_back(u, v);
            } else {
                boundary_faces_.push_back({m, j, d, e});
            }
        }
    }
    const auto slots = system_->set_pattern(unknowns_, pairs);
    for (auto& f : faces_)
        if (f.coupling >= 0)
            f.slots = slots[static_cast<size_t>(f.coupling)];
    pattern_ = unknown_;
}

void Solver::assemble_and_solve() {
    auto& S = *system_;
    const auto& q = p_par_;
    const size_t n = nodes(), N = unknowns_;
    const double dx = q.dx, mu = q.viscosity;
    // a stand-in for the infinite transmissibility between a pure-liquid region and a Dirichlet
    // edge: a million times that of a half-solid node
    const double k_big = 1e6 * q.permeability(0.5);
    if (S.size() != N || pattern_ != unknown_)
        build_faces();
    S.zero();
    double* A = S.values();
    Eigen::VectorXd& b = S.rhs();
    for (size_t m = 0; m < n; ++m) {
        const long u = unknown_[m];
        if (u < 0)
            continue;
        // liquid fraction clamped as in k(eps): a full node enclosed by walls keeps a storage
        const double phi_min = 1.0 - q.permeability.max_solid_fraction;
        const double phi = std::max(1.0 - eps_[m], phi_min);
        const bool has_prev = eps_prev_valid_ && !newly_liquid_[m];
        const double phi_old = has_prev ? std::max(1.0 - eps_prev_[m], phi_min) : phi;
        // The liquid a node holds, phi dx^2 (1 + p / K_f), balanced over the step: the storage
        // is phi_new p_new - phi_old p_old, so a node the solid sweeps through keeps the
        // liquid its pressure had compressed or stretched (with phi_new on both sides the
        // product dphi p / K_f went missing: at the lattice's K_f = 3.35 Pa, where the pressure
        // at a moving grain's faces is of order K_f, a translating disk in a closed box lost
        // 1.3% of the liquid over 10 spacings and the pressure drifted down without bound).
        const double st = phi * dx * dx * storage_per_area_;
        A[S.diagonal_slot(u)] += st;
        b[u] += phi_old * dx * dx * storage_per_area_ * p_[m]; // storage-weighted: merging
                                                               // regions conserves the mass
        // the solid's own volume balance: liquid leaves a node whose liquid fraction shrinks
        if (has_prev)
            b[u] += dx * dx * (phi_old - phi) / q.dt;
    }
    const double gx = q.rho0 * q.body_acceleration[0], gy = q.rho0 * q.body_acceleration[1];
    face_T_.resize(faces_.size());
    face_drive_.resize(faces_.size());
    for (size_t i = 0; i < faces_.size(); ++i) {
        const Face& f = faces_[i];
        if (f.coupling < 0)
            continue; // inside one pure-liquid region
        const size_t m = f.m, j = f.j;
        const double nxd = dx_of[f.d], nyd = dy_of[f.d];
        const double g_n = drive(m, static_cast<long>(j), f.d, gx, gy); // Pa/m along n
        const double T = face_permeability(k_[m], k_[j]) / mu;
        face_T_[i] = T; // the fluxes reuse them
        face_drive_[i] = g_n;
        // the liquid carried with the solid, phi u_s, at the face (a fully solid node carries
        // none: grains sliding on grains move no liquid)
        const double pm = 1.0 - eps_[m], pj = 1.0 - eps_[j];
        const double qs = dx * 0.5 *
                          ((pm * us_[2 * m] + pj * us_[2 * j]) * nxd +
                           (pm * us_[2 * m + 1] + pj * us_[2 * j + 1]) * nyd);
        const double src = qs + T * g_n * dx; // flux out of m not carried by p
        A[f.slots.uu] += T;
        A[f.slots.vv] += T;
        A[f.slots.uv] -= T;
        A[f.slots.vu] -= T;
        b[unknown_[m]] -= src;
        b[unknown_[j]] += src;
    }
    for (const BoundaryFace& f : boundary_faces_) {
        const size_t m = f.m;
        const long u = unknown_[m];
        const double nxd = dx_of[f.d], nyd = dy_of[f.d];
        if (f.j >= 0) { // wall, moving wall or solid zone: the mixture flux is the wall's
            const size_t j = static_cast<size_t>(f.j);
            if (kind_[j] == NodeKind::MovingWall)
                b[u] -= dx * (us_[2 * j] * nxd + us_[2 * j + 1] * nyd);
        } else if (f.edge == Edge::Outflow || f.edge == Edge::Pressure) {
            const double g_n = drive(m, -1, f.d, gx, gy);
            const double pe = f.edge == Edge::Pressure ? q.edge_value[edge_of[f.d]] : 0.0;
            const double T = 2.0 * (std::isinf(k_[m]) ? k_big : k_[m]) / mu;
            const double qs = dx * (1.0 - eps_[m]) * (us_[2 * m] * nxd + us_[2 * m + 1] * nyd);
            A[S.diagonal_slot(u)] += T;
            b[u] += T * pe - qs - T * g_n * dx;
        } else if (f.edge == Edge::Velocity) {
            b[u] -= dx * q.edge_value[edge_of[f.d]] * (nxd + nyd);
        }
    }
    Eigen::VectorXd x(static_cast<Eigen::Index>(N));
    for (size_t m = 0; m < n; ++m) // warm start from the last pressure
        if (unknown_[m] >= 0)
            x[unknown_[m]] = p_[m];
    PressureSystem::Settings set;
    set.solver = q.linear_solver;
    set.cg_tolerance = q.cg_tolerance;
    set.refactor_tolerance = q.refactor_tolerance;
    last_solve_ = S.solve(set, x, steps_ + 1);
    iterations_ = last_solve_.iterations;
    for (size_t m = 0; m < n; ++m)
        p_[m] = unknown_[m] >= 0 ? x[unknown_[m]] : 0.0;
}

// Permeability of the face between two liquid nodes. Harmonic: the two half cells in series (the
// standard two-point flux, exact for layered media). Arithmetic: the liquid of a nearly solid
// node sits at its faces, next to the pore beside it (a film on the grain), and leaves through
// the pore's permeability. A face of a region of infinite permeability takes the other side's
// half-cell value in both.
double Solver::face_permeability(double ki, double kj) const {
    if (std::isinf(ki) || std::isinf(kj) || p_par_.face_mean == FaceMean::Harmonic)
        return 1.0 / (0.5 / ki + 0.5 / kj);
    return 0.5 * (ki + kj);
}

// 12 / (phi h^2), 1/m^2: the cell walls' resistance to the flux q of node m (liquid fraction phi,
// clamped as in k(eps)), in series with 1/k.
double Solver::hele_shaw_resistance(size_t m) const {
    const double h = p_par_.hele_shaw_gap;
    if (!(h > 0))
        return 0;
    const double phi = std::max(1.0 - eps_[m], 1.0 - p_par_.permeability.max_solid_fraction);
    return 12.0 / (phi * h * h);
}

// What drives the relative flux across face d of node m besides the pressure, Pa/m along the
// face normal: rho0 g . n, less the cell walls' drag on the liquid that moves with the solid,
// 12 mu u_s . n / h^2 (u_s the mean of the two nodes at an interior face, the node's own else).
double Solver::drive(size_t m, long j, int d, double rho_gx, double rho_gy) const {
    double g_n = rho_gx * dx_of[d] + rho_gy * dy_of[d];
    const double h = p_par_.hele_shaw_gap;
    if (h > 0) {
        double usx = us_[2 * m], usy = us_[2 * m + 1];
        if (j >= 0 && is_liquid(static_cast<size_t>(j))) {
            usx = 0.5 * (usx + us_[2 * j]);
            usy = 0.5 * (usy + us_[2 * j + 1]);
        }
        g_n -= 12.0 * p_par_.viscosity / (h * h) * (usx * dx_of[d] + usy * dy_of[d]);
    }
    return g_n;
}

// Pressure on a face where the relative flux out of node m is prescribed (wall, moving wall,
// velocity edge): Darcy's law over the half cell, p_face = p_m + dx/2 (-mu flux / k + rho0 g.n),
// with k the permeability of the path the node's liquid takes (wall_path_permeability).
double Solver::wall_face_pressure(size_t m, double flux_out, double rho_g_n) const {
    const double k = wall_path_permeability(m);
    if (std::isinf(k))
        return p_[m];
    return p_[m] + 0.5 * p_par_.dx * (-p_par_.viscosity * flux_out / k + rho_g_n);
}

// With arithmetic face means the liquid of a nearly solid node sits at its faces and leaves
// through the pores beside it; the solve gives it its liquid faces' permeabilities, about half
// the pore's. Its way to a wall face is the same film, so the half cell takes the mean of those
// faces, not the node's own k(eps): a node the solid fills (k(0.99) = 6e-17 m^2) next to a
// wall or the solid zone, its solid moving at 1e-5 m/s, had a face pressure of ~1e2 Pa against
// a node pressure of 0.2 Pa, a pulse 30 x the grains' usual liquid force each time the membrane
// uncovered or covered such a node (case C at scale 0.3: 266 of 32533 coupling steps). Harmonic
// faces (cells in series) keep k(eps).
double Solver::wall_path_permeability(size_t m) const {
    if (p_par_.face_mean != FaceMean::Arithmetic || std::isinf(k_[m]))
        return k_[m];
    double sum = 0;
    int count = 0;
    for (int d = 0; d < 4; ++d) {
        Edge e;
        const long j = neighbour(m, d, &e);
        if (j >= 0 && is_liquid(static_cast<size_t>(j))) {
            sum += face_permeability(k_[m], k_[static_cast<size_t>(j)]);
            ++count;
        }
    }
    return count > 0 ? std::max(k_[m], sum / count) : k_[m];
}

void Solver::initialise_pressure(std::span<const double> p) {
    if (p.size() != nodes())
        throw RuntimeFailure("initialise_pressure: size does not match the lattice");
    p_.assign(p.begin(), p.end());
    for (size_t m = 0; m < nodes(); ++m)
        was_active_[m] = is_liquid(m);
}

void Solver::compute_fluxes_and_forces() {
    const auto& q = p_par_;
    const size_t n = nodes();
    const double dx = q.dx, t = q.thickness, mu = q.viscosity;
    const double k_big = 1e6 * q.permeability(0.5);
    const double gx = q.rho0 * q.body_acceleration[0], gy = q.rho0 * q.body_acceleration[1];
    std::fill(force_.begin(), force_.end(), 0.0);
    std::fill(q_.begin(), q_.end(), 0.0);
    lost_ = {0, 0};
    walls_ = {0, 0};
    pf_sum_.assign(2 * n, 0.0); // sum over faces of p_face n, per node
    // each face once: its pressure and the relative (Darcy) flux along its normal n (out of m)
    for (size_t i = 0; i < faces_.size(); ++i) {
        const Face& f = faces_[i];
        const size_t m = f.m, j = f.j;
        const double nxd = dx_of[f.d], nyd = dy_of[f.d];
        double pface = p_[m], flux = 0;
        if (f.coupling >= 0) {
            const double ki = k_[m], kj = k_[j];
            if (std::isinf(ki))
                pface = p_[m];
            else if (std::isinf(kj))
                pface = p_[j];
            else
                pface = q.face_mean == FaceMean::Arithmetic ? 0.5 * (p_[m] + p_[j])
                                                            : (ki * p_[m] + kj * p_[j]) / (ki + kj);
            flux = face_T_[i] * ((p_[m] - p_[j]) / dx + face_drive_[i]);
        }
        // node m sees the face along +n, node j along -n; the node value of the flux is the mean
        // of its two faces per axis
        pf_sum_[2 * m] += pface * nxd;
        pf_sum_[2 * m + 1] += pface * nyd;
        pf_sum_[2 * j] -= pface * nxd;
        pf_sum_[2 * j + 1] -= pface * nyd;
        q_[2 * m] += 0.5 * flux * nxd;
        q_[2 * m + 1] += 0.5 * flux * nyd;
        q_[2 * j] += 0.5 * flux * nxd;
        q_[2 * j + 1] += 0.5 * flux * nyd;
    }
    for (const BoundaryFace& f : boundary_faces_) {
        const size_t m = f.m;
        const double nxd = dx_of[f.d], nyd = dy_of[f.d];
        const double g_n = drive(m, f.j, f.d, gx, gy);
        const double carried = (1.0 - eps_[m]) * (us_[2 * m] * nxd + us_[2 * m + 1] * nyd);
        double pface = p_[m], flux = 0;
        if (f.j >= 0) {
            const size_t j = static_cast<size_t>(f.j);
            const double un =
                kind_[j] == NodeKind::MovingWall ? us_[2 * j] * nxd + us_[2 * j + 1] * nyd : 0;
            // The liquid at the wall moves with it (u_f . n = u_w . n), so the relative flux
            // through the half cell is phi (u_w - u_s) . n. Taken as u_w - phi u_s (the swept
            // volume, all of it liquid) it demanded, at a node the solid fills and that the
            // plate pushes along, the plate's speed through k(0.99) ~ 6e-17 m^2: face pressures
            // of 1e4 Pa, forces 1e4 x the contacts' each time the plate's band advanced a row
            // (case C at scale 0.3: a grain kicked to 270 x the plate speed at 0.31 d).
            flux = (1.0 - eps_[m]) * un - carried;
            pface = wall_face_pressure(m, flux, g_n);
            force_[2 * j] += pface * nxd * dx * t; // the wall node takes the face pressure
            force_[2 * j + 1] += pface * nyd * dx * t;
        } else if (f.edge == Edge::Outflow || f.edge == Edge::Pressure) {
            pface = f.edge == Edge::Pressure ? q.edge_value[edge_of[f.d]] : 0.0;
            const double kf = 2.0 * (std::isinf(k_[m]) ? k_big : k_[m]);
            flux = kf / mu * ((p_[m] - pface) / dx + g_n);
        } else if (f.edge == Edge::Velocity) {
            flux = q.edge_value[edge_of[f.d]] * (nxd + nyd) - carried;
            pface = wall_face_pressure(m, flux, g_n);
        } else {
            flux = -carried; // a wall edge passes no liquid
            pface = wall_face_pressure(m, flux, g_n);
        }
        pf_sum_[2 * m] += pface * nxd;
        pf_sum_[2 * m + 1] += pface * nyd;
        q_[2 * m] += 0.5 * flux * nxd;
        q_[2 * m + 1] += 0.5 * flux * nyd;
    }
    const double c_hs =
        q.hele_shaw_gap > 0 ? 12.0 * mu / (q.hele_shaw_gap * q.hele_shaw_gap) * dx * dx * t : 0.0;
    const double phi_min = 1.0 - q.permeability.max_solid_fraction;
    for (size_t m = 0; m < n; ++m) {
        if (unknown_[m] < 0)
            continue;
        const double phi = 1.0 - eps_[m];
        double fx = -pf_sum_[2 * m] * dx * t + phi * gx * dx * dx * t;
        double fy = -pf_sum_[2 * m + 1] * dx * t + phi * gy * dx * dx * t;
        if (c_hs > 0) {
            // the part of -grad p that the cell's walls take: phi 12 mu u_f / h^2 per volume,
            // u_f = u_s + q / phi_clamped
            const double r = phi / std::max(phi, phi_min);
            const double wx = c_hs * (r * q_[2 * m] + phi * us_[2 * m]);
            const double wy = c_hs * (r * q_[2 * m + 1] + phi * us_[2 * m + 1]);
            fx -= wx;
            fy -= wy;
            walls_[0] += wx;
            walls_[1] += wy;
        }
        if (eps_[m] > 0) {
            force_[2 * m] += fx;
            force_[2 * m + 1] += fy;
        } else {
            lost_[0] += fx;
            lost_[1] += fy;
        }
        if (std::isinf(k_[m])) // inside a region of no resistance the flux is not defined
            q_[2 * m] = q_[2 * m + 1] = 0;
    }
}

void Solver::step() {
    number_unknowns();
    if (unknowns_ > 0) {
        assemble_and_solve();
        compute_fluxes_and_forces();
    } else {
        std::fill(force_.begin(), force_.end(), 0.0);
        std::fill(q_.begin(), q_.end(), 0.0);
        std::fill(p_.begin(), p_.end(), 0.0);
    }
    eps_prev_ = eps_;
    eps_prev_valid_ = true;
    ++steps_;
    time_ += p_par_.dt;
}

void Solver::hydro_force(std::span<double> out) const {
    std::copy(force_.begin(), force_.end(), out.begin());
}

std::array<double, 2> Solver::total_hydro_force() const {
    std::array<double, 2> f{0, 0};
    for (size_t m = 0; m < nodes(); ++m) {
        f[0] += force_[2 * m];
        f[1] += force_[2 * m + 1];
    }
    return f;
}

void Solver::pressure_change(std::span<double> out) const {
    std::copy(p_.begin(), p_.end(), out.begin());
}

std::vector<double> Solver::velocity() const {
    std::vector<double> u(2 * nodes(), 0.0);
    for (size_t m = 0; m < nodes(); ++m) {
        if (unknown_[m] < 0 || std::isinf(k_[m]))
            continue;
        const double phi = std::max(1.0 - eps_[m], 1.0 - p_par_.permeability.max_solid_fraction);
        u[2 * m] = us_[2 * m] + q_[2 * m] / phi;
        u[2 * m + 1] = us_[2 * m + 1] + q_[2 * m + 1] / phi;
    }
    return u;
}

std::vector<double> Solver::density() const {
    std::vector<double> r(nodes(), p_par_.rho0);
    if (p_par_.bulk_modulus > 0)
        for (size_t m = 0; m < nodes(); ++m)
            if (is_liquid(m))
                r[m] = p_par_.rho0 * (1.0 + p_[m] / p_par_.bulk_modulus);
    return r;
}

std::vector<double> Solver::permeability() const {
    std::vector<double> k(nodes());
    for (size_t m = 0; m < nodes(); ++m)
        k[m] = is_liquid(m) ? k_[m] : 0.0;
    return k;
}

void Solver::check_health() const {
    for (size_t m = 0; m < nodes(); ++m)
        if (!std::isfinite(p_[m]) || !std::isfinite(force_[2 * m]) ||
            !std::isfinite(force_[2 * m + 1]))
            throw RuntimeFailure("darcy step " + std::to_string(steps_) + ": pressure " +
                                 std::to_string(p_[m]) + " Pa / force at node (" +
                                 std::to_string(m % nx()) + ", " + std::to_string(m / nx()) +
                                 ") is not finite");
}

} // namespace mush::darcy

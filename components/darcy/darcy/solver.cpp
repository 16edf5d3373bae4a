#include "darcy/solver.hpp"

#include "common/error.hpp"

#include <Eigen/IterativeLinearSolvers>
#include <Eigen/SparseCholesky>
#include <Eigen/SparseCore>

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
constexpr size_t direct_limit = 20000;   // unknowns above which Automatic uses CG (bench_darcy)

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

struct Solver::LinearSystem {
    using Matrix = Eigen::SparseMatrix<double>;
    Matrix A;
    std::vector<Eigen::Triplet<double>> triplets;
    Eigen::VectorXd b, x;
    Eigen::SimplicialLDLT<Matrix> ldlt;
    Eigen::ConjugateGradient<Matrix, Eigen::Lower | Eigen::Upper, Eigen::IncompleteCholesky<double>>
        cg;
    std::vector<long> pattern; // unknown numbering the LDLT's symbolic analysis was made for
    bool analysed = false;
    std::vector<long> cg_pattern; // and the incomplete Cholesky's
    bool cg_analysed = false;
};

Solver::Solver(Parameters p) : p_par_(std::move(p)), system_(std::make_unique<LinearSystem>()) {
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
    return kind_[m] == NodeKind::Liquid || kind_[m] == NodeKind::PartiallySaturated;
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
    kind_.assign(kinds.begin(), kinds.end());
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
    for (size_t m = 0; m < n; ++m) {
        if (!is_liquid(m)) {
            k_[m] = 0;
            continue;
        }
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

void Solver::assemble_and_solve() {
    auto& S = *system_;
    const auto& q = p_par_;
    const size_t n = nodes(), N = unknowns_;
    const double dx = q.dx, mu = q.viscosity;
    // a stand-in for the infinite transmissibility between a pure-liquid region and a Dirichlet
    // edge: a million times that of a half-solid node
    const double k_big = 1e6 * q.permeability(0.5);
    S.triplets.clear();
    S.b.setZero(static_cast<Eigen::Index>(N));
    Eigen::VectorXd storage = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(N));
    Eigen::VectorXd old = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(N));
    for (size_t m = 0; m < n; ++m) {
        const long u = unknown_[m];
        if (u < 0)
            continue;
        // liquid fraction clamped as in k(eps): a full node enclosed by walls keeps a storage
        const double phi = std::max(1.0 - eps_[m], 1.0 - q.permeability.max_solid_fraction);
        const double s = phi * dx * dx * storage_per_area_;
        storage[u] += s;
        old[u] += s * p_[m]; // storage-weighted: merging regions conserves the liquid's mass
    }
    // the solid's own volume balance: liquid leaves a node whose solid fraction grows
    if (eps_prev_valid_)
        for (size_t m = 0; m < n; ++m)
            if (unknown_[m] >= 0 && !newly_liquid_[m])
                old[unknown_[m]] += dx * dx * (eps_[m] - eps_prev_[m]) / q.dt;
    for (Eigen::Index u = 0; u < static_cast<Eigen::Index>(N); ++u) {
        S.b[u] += old[u];
        S.triplets.emplace_back(u, u, storage[u]);
    }
    const double gx = q.rho0 * q.body_acceleration[0], gy = q.rho0 * q.body_acceleration[1];
    for (size_t m = 0; m < n; ++m) {
        const long u = unknown_[m];
        if (u < 0)
            continue;
        for (int d = 0; d < 4; ++d) {
            const double nxd = dx_of[d], nyd = dy_of[d];
            Edge e = Edge::Wall;
            const long j = neighbour(m, d, &e);
            const double g_n = drive(m, j, d, gx, gy); // rho0 g . n (- wall drag), Pa/m
            if (j >= 0 && is_liquid(static_cast<size_t>(j))) {
                if (d == 0 || d == 2)
                    continue; // each interior face once, from its west/south node
                const long v = unknown_[j];
                if (v == u)
                    continue; // inside one pure-liquid region
                const double kf = face_permeability(k_[m], k_[j]);
                const double T = kf / mu;
                // the liquid carried with the solid, phi u_s, at the face (a fully solid
                // node carries none: grains sliding on grains move no liquid)
                const double pm = 1.0 - eps_[m], pj = 1.0 - eps_[j];
                const double qs = dx * 0.5 *
                                  ((pm * us_[2 * m] + pj * us_[2 * j]) * nxd +
                                   (pm * us_[2 * m + 1] + pj * us_[2 * j + 1]) * nyd);
                const double src = qs + T * g_n * dx; // flux out of m not carried by p
                S.triplets.emplace_back(u, u, T);
                S.triplets.emplace_back(v, v, T);
                S.triplets.emplace_back(u, v, -T);
                S.triplets.emplace_back(v, u, -T);
                S.b[u] -= src;
                S.b[v] += src;
            } else if (j >= 0) { // wall, moving wall or solid zone: the mixture flux is the wall's
                const NodeKind kj = kind_[j];
                if (kj == NodeKind::MovingWall)
                    S.b[u] -= dx * (us_[2 * j] * nxd + us_[2 * j + 1] * nyd);
            } else if (e == Edge::Outflow || e == Edge::Pressure) {
                const double pe = e == Edge::Pressure ? q.edge_value[edge_of[d]] : 0.0;
                const double kf = 2.0 * (std::isinf(k_[m]) ? k_big : k_[m]);
                const double T = kf / mu;
                const double qs = dx * (1.0 - eps_[m]) * (us_[2 * m] * nxd + us_[2 * m + 1] * nyd);
                S.triplets.emplace_back(u, u, T);
                S.b[u] += T * pe - qs - T * g_n * dx;
            } else if (e == Edge::Velocity) {
                S.b[u] -= dx * q.edge_value[edge_of[d]] * (nxd + nyd);
            }
        }
    }
    S.A.resize(static_cast<Eigen::Index>(N), static_cast<Eigen::Index>(N));
    S.A.setFromTriplets(S.triplets.begin(), S.triplets.end());
    const bool direct = q.linear_solver == LinearSolver::Direct ||
                        (q.linear_solver == LinearSolver::Automatic && N <= direct_limit);
    Eigen::VectorXd x0(static_cast<Eigen::Index>(N));
    for (size_t m = 0; m < n; ++m)
        if (unknown_[m] >= 0)
            x0[unknown_[m]] = p_[m];
    // scale so that the storage-dominated and the flux-dominated regimes both condition well
    if (direct) {
        if (!S.analysed || S.pattern != unknown_) {
            S.ldlt.analyzePattern(S.A);
            S.pattern = unknown_;
            S.analysed = true;
        }
        S.ldlt.factorize(S.A);
        if (S.ldlt.info() != Eigen::Success)
            throw RuntimeFailure("darcy step " + std::to_string(steps_ + 1) +
                                 ": the pressure matrix is not positive definite (LDLT failed)");
        S.x = S.ldlt.solve(S.b);
        iterations_ = 0;
    } else {
        S.cg.setTolerance(q.cg_tolerance);
        S.cg.setMaxIterations(
            std::max<long>(1000, static_cast<long>(4 * std::sqrt(double(N)) * 10)));
        // the symbolic part of the incomplete Cholesky (its AMD ordering) only when the node
        // pattern changed; the numeric factorisation every step
        if (!S.cg_analysed || S.cg_pattern != unknown_) {
            S.cg.analyzePattern(S.A);
            S.cg_pattern = unknown_;
            S.cg_analysed = true;
        }
        S.cg.factorize(S.A);
        if (S.cg.info() != Eigen::Success)
            throw RuntimeFailure("darcy step " + std::to_string(steps_ + 1) +
                                 ": incomplete Cholesky of the pressure matrix failed");
        S.x = S.cg.solveWithGuess(S.b, x0);
        iterations_ = static_cast<int>(S.cg.iterations());
        if (S.cg.info() != Eigen::Success)
            throw RuntimeFailure(
                "darcy step " + std::to_string(steps_ + 1) + ": conjugate gradient did not reach " +
                std::to_string(q.cg_tolerance) + " in " + std::to_string(iterations_) +
                " iterations (error " + std::to_string(S.cg.error()) + ")");
    }
    for (size_t m = 0; m < n; ++m)
        p_[m] = unknown_[m] >= 0 ? S.x[unknown_[m]] : 0.0;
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
// velocity edge): Darcy's law over the half cell, p_face = p_m + dx/2 (-mu flux / k + rho0 g.n).
double Solver::wall_face_pressure(size_t m, double flux_out, double rho_g_n) const {
    if (std::isinf(k_[m]))
        return p_[m];
    return p_[m] + 0.5 * p_par_.dx * (-p_par_.viscosity * flux_out / k_[m] + rho_g_n);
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
    std::vector<double> pf_sum(2 * n, 0.0); // sum over faces of p_face n, per node
    for (size_t m = 0; m < n; ++m) {
        if (unknown_[m] < 0)
            continue;
        for (int d = 0; d < 4; ++d) {
            const double nxd = dx_of[d], nyd = dy_of[d];
            Edge e = Edge::Wall;
            const long j = neighbour(m, d, &e);
            const double g_n = drive(m, j, d, gx, gy);
            double pface = p_[m], flux = 0; // flux: relative (Darcy) flux out of m, m/s
            if (j >= 0 && is_liquid(static_cast<size_t>(j))) {
                if (unknown_[j] != unknown_[m]) {
                    const double ki = k_[m], kj = k_[j];
                    if (std::isinf(ki))
                        pface = p_[m];
                    else if (std::isinf(kj))
                        pface = p_[j];
                    else
                        pface = p_par_.face_mean == FaceMean::Arithmetic
                                    ? 0.5 * (p_[m] + p_[j])
                                    : (ki * p_[m] + kj * p_[j]) / (ki + kj);
                    const double kf = face_permeability(ki, kj);
                    flux = kf / mu * ((p_[m] - p_[j]) / dx + g_n);
                }
            } else if (j >= 0) {
                const double un =
                    kind_[j] == NodeKind::MovingWall ? us_[2 * j] * nxd + us_[2 * j + 1] * nyd : 0;
                flux = un - (1.0 - eps_[m]) * (us_[2 * m] * nxd + us_[2 * m + 1] * nyd);
                pface = wall_face_pressure(m, flux, g_n);
                force_[2 * j] += pface * nxd * dx * t; // the wall node takes the face pressure
                force_[2 * j + 1] += pface * nyd * dx * t;
            } else if (e == Edge::Outflow || e == Edge::Pressure) {
                pface = e == Edge::Pressure ? q.edge_value[edge_of[d]] : 0.0;
                const double kf = 2.0 * (std::isinf(k_[m]) ? k_big : k_[m]);
                flux = kf / mu * ((p_[m] - pface) / dx + g_n);
            } else if (e == Edge::Velocity) {
                flux = q.edge_value[edge_of[d]] * (nxd + nyd) -
                       (1.0 - eps_[m]) * (us_[2 * m] * nxd + us_[2 * m + 1] * nyd);
                pface = wall_face_pressure(m, flux, g_n);
            } else {
                flux = -(1.0 - eps_[m]) * (us_[2 * m] * nxd + us_[2 * m + 1] * nyd); // no liquid
                pface = wall_face_pressure(m, flux, g_n);
            }
            pf_sum[2 * m] += pface * nxd;
            pf_sum[2 * m + 1] += pface * nyd;
            // node value of the flux: mean of its two faces per axis
            q_[2 * m] += 0.5 * flux * nxd;
            q_[2 * m + 1] += 0.5 * flux * nyd;
        }
        const double phi = 1.0 - eps_[m];
        double fx = -pf_sum[2 * m] * dx * t + phi * gx * dx * dx * t;
        double fy = -pf_sum[2 * m + 1] * dx * t + phi * gy * dx * dx * t;
        if (q.hele_shaw_gap > 0) {
            // the part of -grad p that the cell's walls take: phi 12 mu u_f / h^2 per volume,
            // u_f = u_s + q / phi_clamped
            const double c = 12.0 * mu / (q.hele_shaw_gap * q.hele_shaw_gap) * dx * dx * t;
            const double phi_c = std::max(phi, 1.0 - q.permeability.max_solid_fraction);
            const double wx = c * (phi / phi_c * q_[2 * m] + phi * us_[2 * m]);
            const double wy = c * (phi / phi_c * q_[2 * m + 1] + phi * us_[2 * m + 1]);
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

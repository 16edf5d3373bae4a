#pragma once
// mush::lbm::Solver — the liquid of the paper (section 2.5): D2Q9 lattice Boltzmann with
// partially saturated cells (Noble & Torczynski 1998, coupled to DEM as Cook et al. 2004),
// half-way bounce-back walls (fixed, moving), a solid zone, periodic/outflow edges and Guo forcing.
//
// Everything that crosses this interface is SI. Arrays are row-major [y][x] over the nx*ny nodes
// (node (x, y) sits at ((x + 1/2) dx, (y + 1/2) dy) from the lower-left corner of the domain);
// vector fields interleave components: v[2*(y*nx + x) + c].
//
// A coupled step, as the coupler drives it:
//     solver.set_node_kind(kinds);                // membrane solid zone, walls, push plate
//     solver.set_solid(solid_fraction, solid_velocity);  // grains mapped to nodes (eps, u_s)
//     solver.step();
//     solver.hydro_force(force);                  // N per node, force ON the solid, depth t
//     solver.pressure_change(dp);                 // Pa, Eq. 10
#include "exchange/node_kind.hpp"
#include "lbm/boundaries/bounce_back.hpp"
#include "lbm/lattice.hpp"
#include "lbm/psm/solid_operator.hpp"
#include "lbm/psm/weighting.hpp"
#include "lbm/sweep.hpp"
#include "lbm/units.hpp"

#include <array>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <span>
#include <string>
#include <vector>

namespace mush::lbm {

enum class CollisionModel { BGK, TRT, MRT };
// Interpolated bounce-back on curved fixed walls (set_wall_fraction): central linear (Ginzburg
// 2008; the wall's place does not move with tau under TRT) or Bouzidi's two-branch rule (2001).
enum class WallInterpolation { CentralLinear, Bouzidi };

struct SolverParameters {
    size_t nx = 0, ny = 0;      // nodes
    double dx = 40e-6;          // m
    double dt = 6.66e-4;        // s
    double rho0 = 2948;         // kg/m^3 (Table 4, simulation B)
    double viscosity = 1.99e-3; // dynamic, Pa s (Table 4, simulation B)
    double thickness = 1.0;     // out-of-plane depth t of the 2D liquid, m (forces scale with it)
    CollisionModel collision = CollisionModel::TRT;
    double trt_magic = 3.0 / 16.0; // Lambda; 3/16 places bounce-back walls exactly half-way
    WallInterpolation wall_interpolation = WallInterpolation::CentralLinear;
    // MRT: rates of the energy e (bulk viscosity) and energy-square eps moments (Lallemand & Luo
    // 2000); the stress moments relax at 1/tau, the fluxes at the rate TRT's Lambda gives.
    double mrt_s_e = 1.64, mrt_s_eps = 1.54;
    PsmWeighting psm_weighting = PsmWeighting::NobleTorczynski;
    SolidOperator solid_operator = SolidOperator::Original;
    // What lies beyond the west, east, south, north edges.
    std::array<Edge, 4> edges = {Edge::Wall, Edge::Wall, Edge::Wall, Edge::Wall};
    // For Zou-He edges: the pressure change dp (Pa, ZouHePressure) or the normal velocity
    // (m/s, ZouHeVelocity: along +x on the west and east edges, along +y on the south and north
    // edges) on the west, east, south, north edges.
    std::array<double, 4> edge_value = {0, 0, 0, 0};
    std::array<double, 2> body_acceleration = {0, 0}; // m/s^2, acts on the liquid (Guo)
    // Hele-Shaw gap h (m) of the cell: through-thickness wall friction -12 mu u / h^2 on the
    // liquid, integrated exactly over the step (forcing/hele_shaw.hpp). 0: off.
    double hele_shaw_gap = 0;
    // He & Luo (1997) incompressible equilibrium: momentum rho0 u instead of rho u, so that the
    // viscous stress does not grow with the density (pressure) level; for channel flows with an
    // open outlet at lattice Mach > ~0.05.
    bool incompressible = false;
    // A node that a wall at rest (solid zone, fixed wall) uncovers or covers after the first step
    // takes its liquid mass from / gives it to the other liquid nodes, so that a closed domain
    // keeps its mass while its boundary moves (false: the uncovered node's mass is new).
    bool conserve_mass_on_conversion = true;
    double max_density_deviation = 0.5; // |rho/rho0 - 1| above this stops the run (runaway)
    // Receives warnings (lattice Mach > 0.1). Default: stderr.
    std::function<void(const std::string&)> warn;
};

class Solver {
  public:
    // Validates the parameters (InputError: tau <= 1/2, bad edges, zero size) and sets the liquid
    // at rest at rho0 everywhere, all nodes Liquid, eps = 0.
    explicit Solver(SolverParameters p);

    size_t nx() const { return p_.nx; }
    size_t ny() const { return p_.ny; }
    size_t nodes() const { return p_.nx * p_.ny; }
    const Units& units() const { return units_; }
    const SolverParameters& parameters() const { return p_; }
    double tau() const { return units_.tau(); }
    long step_count() const { return step_; }
    double time() const { return static_cast<double>(step_) * units_.dt; } // s
    double hele_shaw_rate() const { return hele_shaw_rate_; } // 12 nu dt / h^2 per step

    // --- geometry and state (SI) ---
    // solid_fraction [ny*nx] in [0, 1]; solid_velocity [ny*nx*2] m/s. Partially saturated
    // nodes use both; MovingWall nodes take their wall velocity from solid_velocity.
    // A Liquid node given eps > 0 is treated as partially saturated.
    void set_solid(std::span<const double> solid_fraction, std::span<const double> solid_velocity);
    // [ny*nx]. A node that turns from wall/solid zone into liquid starts at equilibrium with the
    // mean density of its liquid neighbours and its solid velocity; with
    // conserve_mass_on_conversion the liquid mass a wall at rest covers or uncovers is evened out
    // over all liquid nodes (push-plate nodes are not: their bounce-back moves the liquid).
    void set_node_kind(std::span<const exchange::NodeKind> kinds);
    void set_body_acceleration(double ax_m_s2, double ay_m_s2);
    // Curved fixed walls: for the link from liquid node (x, y) along direction i (D2Q9 order, see
    // d2q9.hpp) into a FixedWall node, the fraction q in (0, 1] of the link before the wall
    // surface. Links get interpolated bounce-back (SolverParameters::wall_interpolation); return
    // 0.5 (or leave unset) for half-way.
    void set_wall_fraction(std::function<double(size_t x, size_t y, int i)> q);
    // Equilibrium populations for density [ny*nx] kg/m^3 and velocity [ny*nx*2] m/s.
    void initialise(std::span<const double> density, std::span<const double> velocity);
    void initialise_uniform(double density_kg_m3, double ux_m_s, double uy_m_s);

    // --- time stepping ---
    void step();
    void run(long steps);

    // --- read-out, row-major [ny*nx] (vectors [ny*nx*2]) ---
    // Force ON the solid per node, N, for the depth t: at partially saturated nodes the PSM
    // momentum exchange of the last step, at wall / solid-zone nodes the bounce-back momentum
    // exchange over their links, zero elsewhere.
    void hydro_force(std::span<double> out) const;
    std::vector<double> hydro_force() const;
    std::array<double, 2> total_hydro_force() const; // N, sum over all nodes
    void density(std::span<double> out) const;       // kg/m^3 (rho0 at non-liquid nodes)
    std::vector<double> density() const;
    void pressure_change(std::span<double> out) const; // Pa, (rho - rho0) c_s^2, 0 off liquid
    std::vector<double> pressure_change() const;
    void velocity(std::span<double> out) const; // m/s (wall velocity at wall nodes)
    std::vector<double> velocity() const;
    std::vector<double> solid_fraction() const { return eps_; }
    std::vector<exchange::NodeKind> node_kind() const;
    double total_mass() const;         // kg in the liquid nodes (node mass rho dx^2 t)
    double max_speed() const;          // m/s over liquid nodes
    bool is_liquid(size_t node) const; // Liquid or PartiallySaturated

    // Stops (RuntimeFailure) on NaN or runaway density, naming the step, the node and the value;
    // warns once when the liquid speed exceeds lattice Mach 0.1.
    void check_health();

    // Checkpoint: the populations, geometry and step count; a restart continues bit for bit.
    void write_checkpoint(const std::filesystem::path& file) const;
    void read_checkpoint(const std::filesystem::path& file);

    // Raw lattice access for tests and benchmarks.
    const Lattice& lattice() const { return lat_; }
    size_t active_nodes() const { return active_count_; }

  private:
    // kinds/eps -> padded kinds, runs, links, B. The padded kinds and the wall links depend on
    // the node kinds and the wall fractions only: they are rebuilt when those changed
    // (topology_dirty_), otherwise only the moving walls' link coefficients follow the solid
    // velocity. A coupled run sets kinds and solid every step and the kinds change rarely
    // (the plate and the membrane cross a node every few thousand steps).
    void rebuild();
    void prepare(); // ghost layer + wall slots (+ wall forces) for the current populations
    void sweep();   // one fused stream-and-collide over all active nodes
    void macroscopic(std::vector<double>& drho, std::vector<double>& ux,
                     std::vector<double>& uy) const; // lattice units, drho = rho - 1
    void warn(const std::string& msg) const;

    SolverParameters p_;
    Units units_;
    Lattice lat_;
    std::vector<uint8_t> kind_;           // interior [ny*nx]
    std::vector<uint8_t> kind_pad_;       // padded, ghosts resolved
    std::vector<double> eps_;             // [ny*nx]
    std::vector<double> us_x_, us_y_;     // lattice units [ny*nx]
    std::vector<double> weight_b_;        // [ny*nx]
    std::vector<double> hele_shaw_phi_b_; // [ny*nx] phi((1 - B) a), when the friction is on
    std::vector<uint8_t> node_class_;     // [ny*nx] 0 inactive, 1 liquid, 2 PSM (rebuild's scratch)
    std::vector<double> force_x_, force_y_; // lattice momentum per step [ny*nx]
    std::vector<SweepRun> runs_;
    std::vector<uint32_t> row_first_run_; // runs of row y: [row_first_run_[y], [y+1])
    std::vector<WallLink> links_;
    bool topology_dirty_ = true; // kinds or wall fractions changed since links_ were built
    size_t active_count_ = 0;
    double gx_ = 0, gy_ = 0;    // lattice acceleration
    double hele_shaw_rate_ = 0; // 12 nu dt / h^2, per step
    long step_ = 0;
    bool mach_warned_ = false;
    bool use_avx2_ = false, use_avx512_ = false; // the sweep builds this CPU runs (isa.hpp)
    std::function<double(size_t, size_t, int)> wall_fraction_;
};

CollisionModel parse_collision(const std::string& name);   // "bgk" | "trt" | "mrt"
PsmWeighting parse_psm_weighting(const std::string& name); // "noble-torczynski" | "eps"
SolidOperator
parse_solid_operator(const std::string& name); // "original" | "superposition" | "modified"
// "wall" | "periodic" | "outflow" | "zou-he-pressure" | "zou-he-velocity"
Edge parse_edge(const std::string& name);

} // namespace mush::lbm

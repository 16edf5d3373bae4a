#pragma once
// mush::dem::Simulation — the grain model of the paper (section 2.4, Table 3) as one object that
// owns the simulation state. This is the API another component (the coupler) calls:
//
//   Simulation sim(parameters);                  // or io::read_snapshot(path) for a restart
//   sim.set_external_loads(force, torque);       // per body, N and N m; held until replaced
//   sim.advance(n);                              // n central-difference steps of dt()
//   sim.bodies().position[b], .angle, .velocity, .angular_velocity, .mass, .inertia
//   sim.circles().body[c], .offset[c] (body frame), .radius[c], .position[c] (world)
//   sim.walls()[w].a / .b (segment endpoints), .velocity
//   sim.membrane_chain()                         // body indices, counter-clockwise
//   io::write_snapshot(sim, path)                // restart bit-for-bit (io/snapshot.hpp)
//
// SI units throughout. 2D: a body of union area A has mass rho * A * t, with t the out-of-plane
// thickness (default 1 m as PFC2D). Forces are N (per body of thickness t), 2D stresses N/m.
//
// One step (PFC's cycle): circle world positions from body poses; neighbour list refreshed when
// any circle or wall has moved more than half the Verlet skin since the last build; contact,
// bond, membrane, external and gravity forces; PFC local damping; central-difference update of
// velocities (held at half steps) and positions; walls move and servos update.
// OpenMP runs over contacts (each writes only its own slot) and then over bodies (each gathers
// its own contacts in a fixed order), so results are race-free and identical for any thread count.
#include "body/bodies.hpp"
#include "body/clump_geometry.hpp"
#include "contact/contact_model.hpp"
#include "contact/neighbour_search.hpp"
#include "contact/parallel_bond.hpp"
#include "walls/wall.hpp"

#include <array>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

namespace mush::dem {

struct ContactParameters {
    bool plastic = true;              // grain-grain law of Fig. 2a (false: linear k_n,e)
    double kn_elastic = 4e-3;         // N/m, k_n,e
    double kn_plastic = 1e-7;         // N/m, k_n,p
    double yield_overlap = 4e-7;      // m, U_y = U_0 + dU_y (absolute)
    double kn_membrane = 0.013;       // N/m, k_n,mem (any pair with a membrane circle)
    double kn_wall = 6e-3;            // N/m, k_n,g-w
    double kappa = 2;                 // k_n / k_s
    double friction = 0.05;           // mu (grain-grain and membrane)
    double wall_friction = 0.05;      // mu at walls
    double rolling = 0.5;             // mu_r (0: off)
    double wall_rolling = 0.5;        // mu_r at walls
};

struct Parameters {
    double thickness = 1.0;     // m, out-of-plane thickness t (PFC2D: 1 m)
    double dt = 0;              // s; 0: dt_safety * critical timestep
    double dt_safety = 0.1;
    double local_damping = 0;   // PFC local damping coefficient alpha (0: none; PFC default 0.7)
    Vec2 gravity{0, 0};         // m/s^2
    // kg/m^3: density of a liquid the grains are immersed in (0: none). Gravity then acts with
    // the buoyant weight (m - rho_L V) g, V = union area * thickness, as the liquid's own
    // hydrostatic pressure would give (the coupled LBM liquid carries no gravity).
    double liquid_density = 0;
    // Pa s/m: grain-window friction coefficient c of contact/window_friction.hpp, F = -c A v
    // (0: off).
    double window_friction = 0;
    double skin = 0;            // m, Verlet skin; 0: 0.3 * mean circle radius
    ContactParameters contact;
    ParallelBondParameters bond;
    double membrane_force = 0;  // N, F_N of the membrane constraint (0.25 F_y in the paper)
    // Which motion counts as "outward" for it: the grain's own velocity (false, the paper's
    // Fig. 1h), or its velocity relative to the membrane grains' mean (true: the membrane then
    // resists the sample's change of shape, not its translation; docs/paper-cases.md).
    bool membrane_relative = false;
    // The law of a contact between a membrane grain and a grain inside: false, the membrane's
    // linear k_n,mem (as between membrane grains); true, the grains' elastic-plastic law (the
    // paper exempts from Fig. 2a only grain-wall contacts and the bonded membrane-membrane
    // pairs; which law its FISH code gave a grain touching the membrane it does not say).
    bool membrane_grain_plastic = false;
};

// A contact as seen from outside (output, measurement): forces from the last evaluation.
struct ContactView {
    int32_t circle_i, circle_j;  // circle_j = -1 - wall index for a wall contact
    Vec2 point;                  // m
    Vec2 normal;                 // unit, from i to j (wall: from the wall to the circle)
    Vec2 force_on_j;             // N (the wall's circle is j; i receives the negative)
    double overlap;              // m
    double residual_overlap;     // m (plastic state, 0 for elastic laws)
    bool bonded;
};

struct Energy {
    double kinetic = 0;   // J, translational + rotational, at the force-evaluation time
    double elastic = 0;   // J, stored in contact springs (normal) at that time
};

// Stored state of one circle-circle neighbour pair (persisting contact history).
struct PairState {
    CirclePair pair;
    NormalHistory normal;
    double shear_force = 0;    // N
    double rolling_moment = 0; // N m (on j)
};
struct WallPairState {
    int32_t circle, wall;
    double shear_force = 0, rolling_moment = 0;
    uint64_t key() const { return (uint64_t(uint32_t(circle)) << 32) | uint32_t(wall); }
};

class Simulation {
  public:
    explicit Simulation(Parameters p);

    // --- building ---------------------------------------------------------------------------
    // Adds a rigid clump from circles given in world coordinates; returns its body index.
    // Mass, centroid and inertia from the exact union of the circles; angle starts at 0.
    int32_t add_body(const std::vector<CircleShape>& circles_world, double density_kg_m3,
                     BodyGroup group = BodyGroup::Grain, int64_t id = -1);
    int32_t add_wall(const Wall& w);
    void remove_walls();
    // Installs a parallel bond between two circles of different bodies.
    void add_bond(int32_t circle_a, int32_t circle_b);
    // The membrane: body indices around the sample (either orientation; stored counter-clockwise).
    void set_membrane(std::vector<int32_t> chain);
    void set_parameters(const Parameters& p); // rebuilds the contact models; keeps history

    // --- running ----------------------------------------------------------------------------
    // Per-body external force (N) and torque (N m), applied every step until replaced.
    void set_external_loads(std::vector<Vec2> body_force, std::vector<double> body_torque);
    void step();
    void advance(int64_t n_steps);
    double time() const { return time_; }
    double dt() const;
    int64_t step_count() const { return step_; }
    double critical_timestep() const;

    // --- reading ----------------------------------------------------------------------------
    const Parameters& parameters() const { return params_; }
    const Bodies& bodies() const { return bodies_; }
    const Circles& circles() const { return circles_; }
    const std::vector<Wall>& walls() const { return walls_; }
    std::vector<Wall>& walls() { return walls_; }
    const std::vector<int32_t>& membrane_chain() const { return membrane_; }
    const std::vector<ParallelBond>& bonds() const { return bonds_; }
    const std::vector<Vec2>& external_force() const { return ext_force_; }
    const std::vector<double>& external_torque() const { return ext_torque_; }
    // Touching contacts (overlap > 0) and bonded pairs, with forces from the last evaluation.
    std::vector<ContactView> contacts() const;
    Energy energy() const { return energy_; }
    double max_speed() const;
    int64_t broken_bond_count() const { return broken_bonds_; }
    // The membrane constraint's net force on the sample (N, last evaluation; it flickers with
    // the grains' velocities) and its time integral since this Simulation was made (N s): the
    // difference of two readings over their time apart is its mean over that interval.
    Vec2 membrane_reaction() const { return membrane_reaction_; }
    Vec2 membrane_impulse() const { return membrane_impulse_; }
    int64_t neighbour_rebuilds() const { return rebuilds_; }
    size_t neighbour_pairs() const { return pairs_.size(); }
    // Called with a message when a bond breaks (the executable logs it).
    void on_bond_break(std::function<void(const std::string&)> f) { bond_log_ = std::move(f); }

    // --- restart ------------------------------------------------------------------------------
    // Raw state access for snapshots (io/snapshot.cpp): everything a bit-for-bit restart needs.
    Bodies& mutable_bodies() {
        critical_dt_ = 0; // masses, inertias or circles may change
        return bodies_;
    }
    Circles& mutable_circles() {
        critical_dt_ = 0;
        return circles_;
    }
    std::vector<ParallelBond>& mutable_bonds() {
        critical_dt_ = 0;
        return bonds_;
    }
    std::vector<PairState> pair_states() const;     // touching or history-carrying pairs
    std::vector<WallPairState> wall_pair_states() const;
    void restore(double time, int64_t step, std::vector<PairState> pairs,
                 std::vector<WallPairState> wall_pairs);
    // Replaces bodies and circles wholesale (restart); external loads are reset to zero.
    void set_state(Bodies bodies, Circles circles);
    // Drops the neighbour list so the next step rebuilds it (after external edits of positions).
    void invalidate_neighbours() { need_rebuild_ = true; }

  private:
    void update_circle_positions();
    bool needs_rebuild() const;
    void rebuild();
    void compute_forces();
    void integrate();
    const ContactModel& model(PairKind k) const { return *models_[size_t(k)]; }
    PairKind kind_of(int32_t ci, int32_t cj) const;

    Parameters params_;
    std::array<std::shared_ptr<ContactModel>, size_t(PairKind::Count)> models_;
    Bodies bodies_;
    Circles circles_;
    std::vector<Wall> walls_;
    std::vector<int32_t> membrane_;
    std::vector<ParallelBond> bonds_;
    std::vector<BondSection> bond_sections_;
    std::vector<Vec2> ext_force_;
    std::vector<double> ext_torque_;

    // Neighbour list and history.
    std::vector<PairState> pairs_;
    std::vector<WallPairState> wall_pairs_;
    std::vector<PairState> pending_pairs_;          // restored history waiting for a rebuild
    std::vector<WallPairState> pending_wall_pairs_;
    std::vector<Vec2> circle_at_build_;
    std::vector<Vec2> wall_at_build_;
    bool need_rebuild_ = true;
    double skin_ = 0;
    // Per-pair results of the last evaluation (slots owned by one pair each).
    std::vector<Vec2> pair_force_;   // on j
    std::vector<double> pair_torque_i_, pair_torque_j_, pair_overlap_;
    std::vector<Vec2> wall_force_;   // on the circle
    std::vector<double> wall_torque_, wall_overlap_;
    std::vector<Vec2> bond_force_;   // on b
    std::vector<double> bond_torque_a_, bond_torque_b_;
    // Gather lists: for each body, the (slot, sign) of every pair/wall pair/bond touching it.
    struct Ref {
        int32_t slot;
        int8_t side; // 0: body is i / circle side a; 1: body is j / b
    };
    std::vector<int32_t> gather_begin_;
    std::vector<Ref> gather_pairs_;
    std::vector<int32_t> wall_gather_begin_, wall_gather_;
    std::vector<int32_t> bond_gather_begin_;
    std::vector<Ref> bond_gather_;
    bool bonds_changed_ = true;

    std::vector<Vec2> force_;
    std::vector<double> torque_;
    std::vector<double> gravity_mass_; // kg per body: m, or m - rho_L V with a liquid
    // In-plane area (m^2) and its polar moment (m^4) per body, for the window friction; set with
    // gravity_mass_ when dem.window_friction is on.
    std::vector<double> window_area_, window_polar_;
    // The lightest body (kg) and the smallest circle (m), for the blow-up guard's bound; set with
    // gravity_mass_ (the same events change them).
    double lightest_body_ = 0, smallest_radius_ = 0;
    // critical_timestep() as last computed (s; 0: not known). dt() needs it several times a
    // step when dem.dt = 0 (the generation), and it is a pass over every body; bodies, circles,
    // bonds and parameters change only through add_body, add_bond, set_parameters, set_state,
    // restore and the mutable accessors, which clear it.
    mutable double critical_dt_ = 0;
    Energy energy_;
    double time_ = 0;
    int64_t step_ = 0;
    int64_t broken_bonds_ = 0;
    Vec2 membrane_reaction_{0, 0}; // N
    Vec2 membrane_impulse_{0, 0};  // N s
    int64_t rebuilds_ = 0;
    std::function<void(const std::string&)> bond_log_;
};

} // namespace mush::dem

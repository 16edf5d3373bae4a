#pragma once
// HDF5 snapshots of the DEM state (the schema other components read; SI `units` on every
// dataset):
//   /bodies   id [n] int64, position [n,2] m, angle [n] rad, velocity [n,2] m/s,
//             angular_velocity [n] rad/s, mass [n] kg, inertia [n] kg m^2, group [n] uint8
//             (0 grain, 1 membrane), circle_begin [n+1] int64, external_force [n,2] N,
//             external_torque [n] N m
//   /circles  body [m] int64, offset [m,2] m (body frame), position [m,2] m (world), radius [m] m
//   /walls    endpoints [w,4] m (x_a y_a x_b y_b), velocity [w,2] m/s, segment_xy [2w,2] m,
//             mode [w] int64 (0 prescribed, 1 servo), inward_normal [w,2], target_stress [w] N/m,
//             servo_gain [w], servo_max_speed [w] m/s, span_walls [w,2] int64
//   /membrane body [k] int64, ordered counter-clockwise around the chain
//   /contacts circle_i, circle_j [c] int64 (circle_i = -1 - wall index for wall contacts),
//             point [c,2] m, normal [c,2], force [c,2] N (on circle_j), force_magnitude [c] N,
//             overlap [c] m, residual_overlap [c] m (plastic state), bonded [c] uint8,
//             segment_xy [2c,2] m (circle centre to circle centre / wall point: force chains)
//   /bonds    circle_a, circle_b [b] int64, radius [b] m, normal_force [b] N, shear_force [b] N,
//             moment [b] N m, broken [b] uint8
//   /history  contact history for restarts: pair [h,2] int64, residual_overlap [h] m,
//             shear_force [h] N, rolling_moment [h] N m, wall_pair [g,2] int64,
//             wall_shear_force [g] N, wall_rolling_moment [g] N m
//   /parameters  attributes: every Parameters field (SI)
//   root attributes: time (s), step, thickness (m)
// read_snapshot() rebuilds a Simulation that continues bit-for-bit.
#include "simulation.hpp"

#include <filesystem>

namespace mush::dem::io {

void write_snapshot(const Simulation& sim, const std::filesystem::path& path);
Simulation read_snapshot(const std::filesystem::path& path);

// XDMF beside a series of snapshots: grains (circles as points with a radius for glyphs),
// bodies, force chains and walls, each a temporal collection ParaView opens.
class XdmfSeries {
  public:
    explicit XdmfSeries(std::filesystem::path dir) : dir_(std::move(dir)) {}
    // Adds one snapshot (file name relative to dir) and rewrites the .xmf files.
    void add(const Simulation& sim, const std::string& h5_name);

  private:
    std::filesystem::path dir_;
    struct Entry {
        double time;
        std::string file;
        size_t n_bodies, n_circles, n_contacts, n_walls;
    };
    std::vector<Entry> entries_;
};

} // namespace mush::dem::io

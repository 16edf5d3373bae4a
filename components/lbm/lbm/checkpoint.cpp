// Checkpoint of a Solver: the nine population arrays (padded, exactly as in memory), the geometry
// and the step count, in HDF5. Reading them back and stepping gives bit-for-bit the same lattice as
// never stopping, for the same thread count.
#include "common/error.hpp"
#include "common/h5io.hpp"
#include "common/run_directory.hpp"
#include "lbm/solver.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <initializer_list>
#include <tuple>
#include <utility>
#include <vector>

namespace mush::lbm {

namespace {
// A checkpoint is outside input: each array is checked for its shape and for finite values
// before the solver indexes or steps with it, naming the file, the dataset and the value.
void check_array(const std::filesystem::path& file, const std::string& name,
                 const std::vector<double>& v, const std::vector<hsize_t>& shape,
                 const std::vector<hsize_t>& expected) {
    auto dims = [](const std::vector<hsize_t>& s) {
        std::string out;
        for (auto d : s)
            out += (out.empty() ? "" : " x ") + std::to_string(d);
        return out;
    };
    if (shape != expected)
        throw InputError("checkpoint " + file.string() + ": dataset '" + name + "' is " +
                         dims(shape) + "; expected " + dims(expected));
    for (size_t i = 0; i < v.size(); ++i)
        if (!std::isfinite(v[i]))
            throw InputError("checkpoint " + file.string() + ": dataset '" + name + "' element " +
                             std::to_string(i) + " is " + std::to_string(v[i]) +
                             "; expected a finite number");
}

// What a checkpoint's populations were stepped with beyond tau: a restart continues the same
// physics, so a run set otherwise is refused, naming the option. Each entry is written as a
// text attribute "physics.<option key>".
template <class E, class Parse>
std::string name_of(E value, Parse parse, std::initializer_list<const char*> names) {
    for (const char* n : names)
        if (parse(n) == value)
            return n;
    return "?";
}
std::string exact(double v) {
    char b[40];
    std::snprintf(b, sizeof b, "%.17g", v);
    return b;
}
std::vector<std::pair<std::string, std::string>> physics_record(const SolverParameters& p) {
    std::vector<std::pair<std::string, std::string>> r;
    r.emplace_back("lbm.collision", name_of(p.collision, parse_collision, {"bgk", "trt", "mrt"}));
    if (p.collision != CollisionModel::BGK)
        r.emplace_back("lbm.trt_magic", exact(p.trt_magic));
    if (p.collision == CollisionModel::MRT) {
        r.emplace_back("lbm.mrt_s_e", exact(p.mrt_s_e));
        r.emplace_back("lbm.mrt_s_eps", exact(p.mrt_s_eps));
    }
    r.emplace_back("lbm.incompressible", p.incompressible ? "true" : "false");
    r.emplace_back("lbm.psm_weighting",
                   name_of(p.psm_weighting, parse_psm_weighting, {"noble-torczynski", "eps"}));
    r.emplace_back("lbm.solid_operator", name_of(p.solid_operator, parse_solid_operator,
                                                 {"original", "superposition", "modified"}));
    const char* sides[4] = {"west", "east", "south", "north"};
    for (int e = 0; e < 4; ++e) {
        const std::string key = std::string("lbm.edge_") + sides[e];
        r.emplace_back(
            key, name_of(p.edges[size_t(e)], parse_edge,
                         {"wall", "periodic", "outflow", "zou-he-pressure", "zou-he-velocity"}));
        if (p.edges[size_t(e)] == Edge::ZouHePressure || p.edges[size_t(e)] == Edge::ZouHeVelocity)
            r.emplace_back(key + "_value", exact(p.edge_value[size_t(e)]));
    }
    r.emplace_back("lbm.hele_shaw_gap", exact(p.hele_shaw_gap));
    r.emplace_back("lbm.thickness", exact(p.thickness));
    // Recorded since 2026-12-25 (checkpoints before lack them and are not refused for it): how
    // a node that changes kind gets its mass, and the interpolation of off-lattice wall links
    // (no option key: the validation cases set it).
    r.emplace_back("lbm.node_conversion",
                   p.conserve_mass_on_conversion ? "conserve-mass" : "neighbour-density");
    r.emplace_back("wall_interpolation", p.wall_interpolation == WallInterpolation::CentralLinear
                                             ? "central-linear"
                                             : "bouzidi");
    return r;
}
bool recorded_later(const std::string& key) {
    return key == "lbm.node_conversion" || key == "wall_interpolation";
}
} // namespace

void Solver::write_checkpoint(const std::filesystem::path& file) const {
    AtomicFile out(file);
    {
        h5::Handle f = h5::create_file(out.temp_path());
        h5::attr(f, "program", std::string("mush-lbm"));
        h5::attr(f, "format", std::string("mush.lbm.checkpoint.1"));
        h5::attr(f, "nx", static_cast<int64_t>(p_.nx));
        h5::attr(f, "ny", static_cast<int64_t>(p_.ny));
        h5::attr(f, "step", static_cast<int64_t>(step_));
        h5::attr(f, "dx", p_.dx);
        h5::attr(f, "dt", p_.dt);
        h5::attr(f, "rho0", p_.rho0);
        h5::attr(f, "viscosity", p_.viscosity);
        h5::attr(f, "tau", units_.tau());
        for (const auto& [key, value] : physics_record(p_))
            h5::attr(f, "physics." + key, value);
        h5::attr(f, "body_acceleration_x", gx_ * units_.acceleration_scale());
        h5::attr(f, "body_acceleration_y", gy_ * units_.acceleration_scale());
        h5::Handle g = h5::open_or_create_group(f, "populations");
        const std::vector<hsize_t> shape = {p_.ny + 2, p_.nx + 2};
        for (int i = 0; i < d2q9::q; ++i)
            h5::write(g, "h" + std::to_string(i), lat_.f[i], shape, "1"); // f_i - w_i
        const std::vector<hsize_t> s2 = {p_.ny, p_.nx}, s3 = {p_.ny, p_.nx, 2};
        h5::write(f, "node_kind", kind_, s2, "1");
        h5::write(f, "solid_fraction", eps_, s2, "1");
        std::vector<double> us(2 * nodes());
        const double vs = units_.velocity_scale();
        for (size_t m = 0; m < nodes(); ++m) {
            us[2 * m] = us_x_[m] * vs;
            us[2 * m + 1] = us_y_[m] * vs;
        }
        h5::write(f, "solid_velocity", us, s3, "m/s");
        // The force the last step gave the partially saturated nodes (what hydro_force()
        // returns): a restart that reports before it steps reports it, not zero. Lattice units,
        // kept exact; x rho0 dx^3 thickness / dt^2 gives N.
        std::vector<double> fl(2 * nodes());
        for (size_t m = 0; m < nodes(); ++m) {
            fl[2 * m] = force_x_[m];
            fl[2 * m + 1] = force_y_[m];
        }
        h5::write(f, "psm_force_lattice", fl, s3, "1 (lattice: x rho0 dx^3 thickness / dt^2 = N)");
        h5::close_written(f, file);
    }
    out.commit();
}

void Solver::read_checkpoint(const std::filesystem::path& file) {
    h5::Handle f = h5::open_file(file);
    const std::string format =
        h5::has_attr(f, "format") ? h5::read_attr_string(f, "format") : std::string("(none)");
    if (format != "mush.lbm.checkpoint.1")
        throw InputError("checkpoint " + file.string() + " has format '" + format +
                         "'; this mush-lbm reads 'mush.lbm.checkpoint.1'");
    const auto nx = h5::read_attr_int(f, "nx"), ny = h5::read_attr_int(f, "ny");
    if (nx != static_cast<int64_t>(p_.nx) || ny != static_cast<int64_t>(p_.ny))
        throw InputError("checkpoint " + file.string() + " is " + std::to_string(nx) + " x " +
                         std::to_string(ny) + " nodes; this solver is " + std::to_string(p_.nx) +
                         " x " + std::to_string(p_.ny));
    const double tau = h5::read_attr_double(f, "tau");
    if (!(std::abs(tau - units_.tau()) <= 1e-12 * tau)) // NaN fails too
        throw InputError("checkpoint " + file.string() +
                         " was written with tau = " + std::to_string(tau) +
                         "; this solver has tau = " + std::to_string(units_.tau()) +
                         " (dx, dt, rho0 or viscosity differ)");
    // The same tau from another dx, dt, rho0 and viscosity reads the populations at another
    // physical scale (twice the mass at twice rho0): refused, naming the key.
    for (const auto& [key, unit, value] :
         {std::tuple{"lbm.dx", "m", p_.dx}, std::tuple{"lbm.dt", "s", p_.dt},
          std::tuple{"lbm.rho0", "kg/m^3", p_.rho0},
          std::tuple{"lbm.viscosity", "Pa s", p_.viscosity}}) {
        const double stored = h5::read_attr_double(f, std::string(key).substr(4));
        if (!(std::abs(stored - value) <= 1e-12 * std::abs(value)))
            throw InputError(
                "checkpoint " + file.string() + " was written with " + key + " = " + exact(stored) +
                " " + unit + "; this run has " + key + " = " + exact(value) + " " + unit +
                " (a restart continues the checkpoint's physics: set " + key + " as it was)");
    }
    // Checkpoints before 2026-12-24 hold tau only.
    if (h5::has_attr(f, "physics.lbm.collision")) {
        for (const auto& [key, value] : physics_record(p_)) {
            const std::string name = "physics." + key;
            if (!h5::has_attr(f, name) && recorded_later(key))
                continue;
            const std::string stored =
                h5::has_attr(f, name) ? h5::read_attr_string(f, name) : std::string("(not set)");
            if (stored != value)
                throw InputError("checkpoint " + file.string() + " was stepped with " + key +
                                 " = " + stored + "; this run has " + key + " = " + value +
                                 " (a restart continues the checkpoint's physics: set " + key +
                                 " as it was)");
        }
    }
    std::vector<hsize_t> shape;
    const auto kinds = h5::read<uint8_t>(f, "node_kind", &shape, 2);
    const auto eps = h5::read<double>(f, "solid_fraction", &shape, 2);
    check_array(file, "solid_fraction", eps, shape, {p_.ny, p_.nx});
    const auto us = h5::read<double>(f, "solid_velocity", &shape, 3);
    check_array(file, "solid_velocity", us, shape, {p_.ny, p_.nx, 2});
    std::vector<exchange::NodeKind> k(kinds.size());
    for (size_t i = 0; i < k.size(); ++i)
        k[i] = static_cast<exchange::NodeKind>(kinds[i]);
    // Geometry first (it may initialise nodes), then the populations overwrite everything.
    set_solid(eps, us);
    set_node_kind(k);
    const double gx = h5::read_attr_double(f, "body_acceleration_x"),
                 gy = h5::read_attr_double(f, "body_acceleration_y");
    if (!std::isfinite(gx) || !std::isfinite(gy))
        throw InputError("checkpoint " + file.string() + ": body acceleration (" +
                         std::to_string(gx) + ", " + std::to_string(gy) +
                         ") m/s^2; expected finite numbers");
    // Part of the physics too: refused when the run sets another (it used to be taken from the
    // checkpoint over the run's lbm.body_ax / lbm.body_ay without a word).
    const double ax = gx_ * units_.acceleration_scale(), ay = gy_ * units_.acceleration_scale();
    auto same = [](double a, double b) {
        return std::abs(a - b) <= 1e-12 * std::max(std::abs(a), std::abs(b));
    };
    if (!same(gx, ax) || !same(gy, ay))
        throw InputError("checkpoint " + file.string() + " was stepped with a body acceleration (" +
                         exact(gx) + ", " + exact(gy) + ") m/s^2; this run has (" + exact(ax) +
                         ", " + exact(ay) +
                         ") m/s^2 (lbm.body_ax, lbm.body_ay: set them as they were)");
    h5::Handle g = h5::open_group(f, "populations");
    for (int i = 0; i < d2q9::q; ++i) {
        auto v = h5::read<double>(g, "h" + std::to_string(i), &shape, 2);
        if (v.size() != lat_.padded)
            throw InputError("checkpoint " + file.string() + ": population array h" +
                             std::to_string(i) + " has the wrong size");
        check_array(file, "populations/h" + std::to_string(i), v, shape, {p_.ny + 2, p_.nx + 2});
        lat_.f[i] = std::move(v);
    }
    const int64_t step = h5::read_attr_int(f, "step");
    // Time is step * dt in a double: beyond 2^53 steps it no longer counts (and step + 1
    // overflows at the end of int64, found by fuzz_lbm_checkpoint_edits).
    constexpr int64_t max_step = int64_t{1} << 53;
    if (step < 0 || step > max_step)
        throw InputError("checkpoint " + file.string() + ": step " + std::to_string(step) +
                         "; expected in [0, 2^53]");
    step_ = step;
    prepare();
    // After prepare(), which clears them: the last step's force (checkpoints before 2026-12-25
    // lack it, and read zero until the next step as before).
    if (h5::exists(f, "psm_force_lattice")) {
        const auto fl = h5::read<double>(f, "psm_force_lattice", &shape, 3);
        check_array(file, "psm_force_lattice", fl, shape, {p_.ny, p_.nx, 2});
        for (size_t m = 0; m < nodes(); ++m) {
            force_x_[m] = fl[2 * m];
            force_y_[m] = fl[2 * m + 1];
        }
    }
}

} // namespace mush::lbm

// A minimal executable playing the DEM role, written for the coupler's tests: rigid disks in
// free flight under the liquid's force, v += F/m dt, x += v dt. It proves that any executable
// speaking the exchange schema can be coupled, and lets the tests kill, stop or crash a peer.
#include "common/error.hpp"
#include "common/h5io.hpp"
#include "common/options.hpp"
#include "common/run_directory.hpp"
#include "exchange/endpoint.hpp"

#include <cmath>
#include <csignal>
#include <cstdlib>
#include <unistd.h>

using namespace mush;
using namespace mush::exchange;

static int body(int argc, char** argv) {
    Options o("peer-dem", "test peer in the DEM role: free disks under the coupling force");
    o.integer("dem.bodies_x", 4, "1", "disks along x", 1, 1000)
        .integer("dem.bodies_y", 4, "1", "disks along y", 1, 1000)
        .real("dem.radius", 100e-6, "m", "disk radius", 0, 1, true)
        .real("dem.spacing", 400e-6, "m", "centre spacing", 0, 1, true)
        .real("dem.origin", 400e-6, "m", "position of the first disk (x = y)")
        .real("dem.density", 2500, "kg/m^3", "disk density", 0, 1e6, true)
        .real("dem.thickness", 1.0, "m", "out-of-plane thickness", 0, 10, true)
        .real("dem.vx", 1e-3, "m/s", "initial velocity x")
        .real("dem.vy", 0.0, "m/s", "initial velocity y")
        .real("dem.dt", 1e-6, "s", "timestep", 0, 1, true)
        .integer("dem.crash_at_step", -1, "1", "abort() at this coupling step (test faults)", -1,
                 1000000000)
        .integer("dem.hang_at_step", -1, "1", "stop answering at this coupling step", -1,
                 1000000000)
        .text("out", ".", "run directory");
    declare_coupling_options(o);
    if (!o.parse(argc, argv))
        return 0;
    if (o.get_text("couple.prefix").empty())
        throw InputError("peer-dem runs only under mush-couple (couple.prefix is empty)");
    size_t nx = o.get_integer("dem.bodies_x"), ny = o.get_integer("dem.bodies_y"), n = nx * ny;
    double r = o.get_real("dem.radius"),
           mass = o.get_real("dem.density") * M_PI * r * r * o.get_real("dem.thickness");
    double inertia = 0.5 * mass * r * r;
    std::vector<double> pos(2 * n), vel(2 * n), ang(n, 0), omg(n, 0);
    for (size_t j = 0; j < ny; ++j)
        for (size_t i = 0; i < nx; ++i) {
            size_t b = j * nx + i;
            pos[2 * b] = o.get_real("dem.origin") + i * o.get_real("dem.spacing");
            pos[2 * b + 1] = o.get_real("dem.origin") + j * o.get_real("dem.spacing");
            vel[2 * b] = o.get_real("dem.vx");
            vel[2 * b + 1] = o.get_real("dem.vy");
        }
    double dt = o.get_real("dem.dt"), t = 0;
    if (!o.get_text("couple.restart").empty()) {
        auto f = h5::open_file(o.get_text("couple.restart"));
        pos = h5::read<double>(f, "position");
        vel = h5::read<double>(f, "velocity");
        ang = h5::read<double>(f, "angle");
        omg = h5::read<double>(f, "angular_velocity");
        t = h5::read_attr_double(f, "time");
    }
    Endpoint ep(o.get_text("couple.prefix"), ComponentRole::Dem, o.get_real("couple.timeout_s"));
    Message state(dem_state()), in(dem_input());
    long sub = o.get_integer("couple.substeps");
    auto publish = [&](int64_t step) {
        std::vector<int64_t> id(n), cb(n);
        for (size_t b = 0; b < n; ++b)
            id[b] = cb[b] = static_cast<int64_t>(b);
        state.step = step;
        state.time_s = t;
        state.put("bodies/id", id, {n});
        state.put("bodies/position", pos, {n, 2});
        state.put("bodies/angle", ang, {n});
        state.put("bodies/velocity", vel, {n, 2});
        state.put("bodies/angular_velocity", omg, {n});
        state.put("bodies/mass", std::vector<double>(n, mass), {n});
        state.put("bodies/inertia", std::vector<double>(n, inertia), {n});
        state.put("circles/body", cb, {n});
        state.put("circles/offset", std::vector<double>(2 * n, 0.0), {n, 2});
        state.put("circles/radius", std::vector<double>(n, r), {n});
        state.put("walls/endpoints", std::vector<double>(), {0, 4});
        state.put("walls/velocity", std::vector<double>(), {0, 2});
        state.put("membrane/body", std::vector<int64_t>(), {0});
        ep.publish(state);
    };
    publish(0);
    for (;;) {
        ep.receive(in);
        if (in.command == "stop")
            break;
        if (in.command == "checkpoint") {
            AtomicFile af(checkpoint_path(o.get_text("couple.checkpoint_dir"), in.step - 1));
            {
                auto f = h5::create_file(af.temp_path());
                h5::write(f, "position", pos, {n, 2}, "m");
                h5::write(f, "velocity", vel, {n, 2}, "m/s");
                h5::write(f, "angle", ang, {n}, "rad");
                h5::write(f, "angular_velocity", omg, {n}, "rad/s");
                h5::attr(f, "time", t);
            }
            af.commit();
        }
        if (in.step == o.get_integer("dem.crash_at_step"))
            std::abort();
        if (in.step == o.get_integer("dem.hang_at_step"))
            for (;;)
                pause();
        const auto& f = in.f64("body_force");
        const auto& tq = in.f64("body_torque");
        for (long s = 0; s < sub; ++s) {
            for (size_t b = 0; b < n; ++b) {
                vel[2 * b] += dt * f[2 * b] / mass;
                vel[2 * b + 1] += dt * f[2 * b + 1] / mass;
                omg[b] += dt * tq[b] / inertia;
                pos[2 * b] += dt * vel[2 * b];
                pos[2 * b + 1] += dt * vel[2 * b + 1];
                ang[b] += dt * omg[b];
            }
            t += dt;
        }
        publish(in.step);
    }
    RunDirectory rd(o.get_text("out"));
    nlohmann::json j;
    double px = 0, py = 0;
    for (size_t b = 0; b < n; ++b) {
        px += mass * vel[2 * b];
        py += mass * vel[2 * b + 1];
    }
    j["momentum_x"] = px;
    j["momentum_y"] = py;
    j["time_s"] = t;
    rd.write_json("summary.json", j);
    return 0;
}

int main(int argc, char** argv) {
    return mush::run_main("peer-dem", body, argc, argv);
}

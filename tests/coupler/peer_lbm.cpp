// A minimal executable playing the LBM role, written for the coupler's tests: a liquid at rest
// that pulls on the solid with a linear drag, f = -gamma * solid_fraction * u_s * dx^2 per node.
#include "common/error.hpp"
#include "common/h5io.hpp"
#include "common/options.hpp"
#include "common/run_directory.hpp"
#include "exchange/endpoint.hpp"

#include <csignal>
#include <cstdlib>
#include <unistd.h>

using namespace mush;
using namespace mush::exchange;

static int body(int argc, char** argv) {
    Options o("peer-lbm", "test peer in the LBM role: linear drag against a liquid at rest");
    o.integer("lbm.nx", 64, "1", "nodes along x", 2, 100000)
        .integer("lbm.ny", 64, "1", "nodes along y", 2, 100000)
        .real("lbm.dx", 40e-6, "m", "spacing", 0, 1, true)
        .real("lbm.dt", 1e-4, "s", "timestep", 0, 1, true)
        .real("lbm.gamma", 1e3, "N s/m^4", "drag per unit solid area and velocity", 0, 1e30)
        .integer("lbm.crash_at_step", -1, "1", "abort() at this coupling step", -1, 1000000000)
        .integer("lbm.hang_at_step", -1, "1", "stop answering at this coupling step", -1,
                 1000000000)
        .text("out", ".", "run directory");
    declare_coupling_options(o);
    if (!o.parse(argc, argv))
        return 0;
    if (o.get_text("couple.prefix").empty())
        throw InputError("peer-lbm runs only under mush-couple (couple.prefix is empty)");
    Endpoint ep(o.get_text("couple.prefix"), ComponentRole::Lbm, o.get_real("couple.timeout_s"));
    Message in(lbm_input()), out(lbm_output());
    double dx = o.get_real("lbm.dx"), gamma = o.get_real("lbm.gamma");
    size_t ny = o.get_integer("lbm.ny"), nx = o.get_integer("lbm.nx");
    for (;;) {
        ep.receive(in);
        if (in.command == "stop")
            break;
        if (in.command == "checkpoint") { // stateless liquid: the checkpoint records the step only
            AtomicFile af(checkpoint_path(o.get_text("couple.checkpoint_dir"), in.step - 1));
            {
                auto f = h5::create_file(af.temp_path());
                h5::attr(f, "step", static_cast<int64_t>(in.step - 1));
            }
            af.commit();
        }
        if (in.step == o.get_integer("lbm.crash_at_step"))
            std::abort();
        if (in.step == o.get_integer("lbm.hang_at_step"))
            for (;;)
                pause();
        const auto& eps = in.f64("solid_fraction");
        const auto& us = in.f64("solid_velocity");
        if (eps.size() != nx * ny)
            throw InputError("lbm_input has " + std::to_string(eps.size()) +
                             " nodes, lbm.nx * lbm.ny = " + std::to_string(nx * ny));
        std::vector<double> f(2 * nx * ny);
        for (size_t k = 0; k < nx * ny; ++k) {
            f[2 * k] = -gamma * eps[k] * us[2 * k] * dx * dx;
            f[2 * k + 1] = -gamma * eps[k] * us[2 * k + 1] * dx * dx;
        }
        out.step = in.step;
        out.time_s = in.time_s;
        out.put("hydro_force", std::move(f), {ny, nx, 2});
        out.put("pressure", std::vector<double>(nx * ny, 0.0), {ny, nx});
        ep.publish(out);
    }
    return 0;
}

int main(int argc, char** argv) {
    return mush::run_main("peer-lbm", body, argc, argv);
}

#include "app/output.hpp"

#include "common/h5io.hpp"
#include "common/run_directory.hpp"

#include <cstdio>

namespace mush::lbm::app {

std::string FieldWriter::write(const Solver& s) {
    char name[64];
    std::snprintf(name, sizeof name, "fields_%08ld.h5", s.step_count());
    const size_t nx = s.nx(), ny = s.ny();
    const std::vector<hsize_t> s2 = {ny, nx}, s3 = {ny, nx, 2};
    {
        AtomicFile out(dir_ / name);
        {
            h5::Handle f = h5::create_file(out.temp_path());
            h5::attr(f, "step", static_cast<int64_t>(s.step_count()));
            h5::attr(f, "time", s.time());
            h5::attr(f, "dx", s.units().dx);
            h5::attr(f, "dt", s.units().dt);
            h5::attr(f, "rho0", s.units().rho0);
            h5::attr(f, "tau", s.tau());
            h5::attr(f, "thickness", s.units().thickness);
            h5::attr(f, "layout", std::string("row-major [y][x]; node (x, y) at ((x+1/2) dx, "
                                              "(y+1/2) dx)"));
            h5::write(f, "density", s.density(), s2, "kg/m^3");
            h5::write(f, "velocity", s.velocity(), s3, "m/s");
            h5::write(f, "pressure_change", s.pressure_change(), s2, "Pa");
            h5::write(f, "solid_fraction", s.solid_fraction(), s2, "1");
            h5::write(f, "hydro_force", s.hydro_force(), s3, "N");
            const auto kinds = s.node_kind();
            std::vector<uint8_t> k(kinds.size());
            for (size_t i = 0; i < k.size(); ++i)
                k[i] = static_cast<uint8_t>(kinds[i]);
            h5::write(f, "node_kind", k, s2, "1");
            h5::close_written(f, out.final_path());
        }
        out.commit();
    }
    xdmf::UniformGrid2D g;
    g.time = s.time();
    g.nx = nx;
    g.ny = ny;
    g.dx = g.dy = s.units().dx;
    g.origin_x = g.origin_y = 0.5 * s.units().dx;
    const std::string f = name;
    g.attributes = {
        {"density", f + ":/density", {ny, nx}, false, "Float", 8},
        {"velocity", f + ":/velocity", {ny, nx, 2}, true, "Float", 8},
        {"pressure_change", f + ":/pressure_change", {ny, nx}, false, "Float", 8},
        {"solid_fraction", f + ":/solid_fraction", {ny, nx}, false, "Float", 8},
        {"hydro_force", f + ":/hydro_force", {ny, nx, 2}, true, "Float", 8},
        {"node_kind", f + ":/node_kind", {ny, nx}, false, "UChar", 1},
    };
    xmf_.add(g);
    xmf_.write(dir_ / "lbm.xmf");
    return f;
}

} // namespace mush::lbm::app

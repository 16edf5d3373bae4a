#include "paper/liquid_field.hpp"

#include "common/error.hpp"
#include "common/h5io.hpp"
#include "exchange/node_kind.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace mush::analysis::paper {

LiquidField read_liquid_field(const std::filesystem::path& path, double ox, double oy) {
    h5::Handle f = h5::open_file(path);
    LiquidField L;
    std::vector<hsize_t> shape;
    L.pressure_change = h5::read<double>(f, "pressure_change", &shape, 2);
    L.ny = size_t(shape[0]);
    L.nx = size_t(shape[1]);
    std::vector<hsize_t> vs, ks;
    L.velocity = h5::read<double>(f, "velocity", &vs, 3);
    L.node_kind = h5::read<uint8_t>(f, "node_kind", &ks, 2);
    if (vs[0] != shape[0] || vs[1] != shape[1] || vs[2] != 2 || ks[0] != shape[0] ||
        ks[1] != shape[1])
        throw InputError("'" + path.string() +
                         "': velocity / node_kind do not match pressure_change [" +
                         std::to_string(L.ny) + ", " + std::to_string(L.nx) + "]");
    L.dx = h5::read_attr_double(f, "dx");
    if (!(L.dx > 0))
        throw InputError("'" + path.string() + "': attribute dx must be > 0");
    L.time_s = h5::has_attr(f, "time") ? h5::read_attr_double(f, "time") : 0;
    L.step = h5::has_attr(f, "step") ? long(h5::read_attr_int(f, "step")) : 0;
    L.origin_x = ox;
    L.origin_y = oy;
    return L;
}

std::vector<uint8_t> polygon_mask(const LiquidField& f, const std::vector<Point2>& poly) {
    std::vector<uint8_t> mask(f.nx * f.ny, 0);
    const size_t n = poly.size();
    if (n < 3)
        return mask;
    std::vector<double> xs;
    for (size_t j = 0; j < f.ny; ++j) {
        const double y = f.node_y(j);
        xs.clear();
        for (size_t k = 0; k < n; ++k) {
            const Point2& a = poly[k];
            const Point2& b = poly[(k + 1) % n];
            if ((a.y <= y) != (b.y <= y))
                xs.push_back(a.x + (y - a.y) / (b.y - a.y) * (b.x - a.x));
        }
        std::sort(xs.begin(), xs.end());
        for (size_t p = 0; p + 1 < xs.size(); p += 2) {
            // Nodes with xs[p] < x < xs[p+1]: i from ceil((xs[p] - o)/dx - 1/2).
            const double i0 = std::ceil((xs[p] - f.origin_x) / f.dx - 0.5);
            const double i1 = std::floor((xs[p + 1] - f.origin_x) / f.dx - 0.5);
            for (double i = std::max(0.0, i0); i <= std::min(double(f.nx) - 1, i1); ++i)
                mask[j * f.nx + size_t(i)] = 1;
        }
    }
    return mask;
}

MeanPressure mean_pressure_change(const LiquidField& f, const std::vector<Point2>& poly) {
    const auto mask = polygon_mask(f, poly);
    MeanPressure m;
    double sum = 0;
    for (size_t k = 0; k < mask.size(); ++k)
        if (mask[k] && exchange::carries_liquid(f.node_kind[k])) {
            sum += f.pressure_change[k];
            ++m.nodes;
        }
    m.mean_Pa = m.nodes > 0 ? sum / double(m.nodes) : std::numeric_limits<double>::quiet_NaN();
    return m;
}

std::vector<double> speed_over_plate_speed(const LiquidField& f, double v) {
    std::vector<double> out(f.nx * f.ny, std::numeric_limits<double>::quiet_NaN());
    if (!(v > 0))
        throw InputError("liquid speed map: plate speed must be > 0 m/s (got " + std::to_string(v) +
                         ")");
    for (size_t k = 0; k < out.size(); ++k)
        if (exchange::carries_liquid(f.node_kind[k]))
            out[k] = std::hypot(f.velocity[2 * k], f.velocity[2 * k + 1]) / v;
    return out;
}

} // namespace mush::analysis::paper

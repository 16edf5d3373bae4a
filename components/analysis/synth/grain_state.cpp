#include "synth/grain_state.hpp"

#include "common/error.hpp"
#include "common/h5io.hpp"
#include "common/run_directory.hpp"

#include <cmath>
#include <random>
#include <unordered_map>

namespace mush::analysis {

double GrainState::total_area() const {
    double a = 0;
    for (double ri : r)
        a += M_PI * ri * ri;
    return a;
}

GrainState read_dem_snapshot(const std::filesystem::path& path) {
    h5::Handle f = h5::open_file(path);
    std::vector<hsize_t> ps, rs;
    auto pos = h5::read<double>(f, "/circles/position", &ps, 2);
    auto rad = h5::read<double>(f, "/circles/radius", &rs, 1);
    if (ps[1] != 2)
        throw InputError("'" + path.string() + "': /circles/position has shape [" +
                         std::to_string(ps[0]) + ", " + std::to_string(ps[1]) +
                         "], expected [m, 2] (x, y in m)");
    if (rs[0] != ps[0])
        throw InputError("'" + path.string() + "': /circles/radius has " + std::to_string(rs[0]) +
                         " entries but /circles/position has " + std::to_string(ps[0]));
    GrainState g;
    for (size_t i = 0; i < rs[0]; ++i) {
        if (!(rad[i] > 0) || !std::isfinite(pos[2 * i]) || !std::isfinite(pos[2 * i + 1]))
            throw InputError("'" + path.string() + "': circle " + std::to_string(i) +
                             " has radius " + std::to_string(rad[i]) + " m or a non-finite centre");
        g.x.push_back(pos[2 * i]);
        g.y.push_back(pos[2 * i + 1]);
        g.r.push_back(rad[i]);
    }
    if (h5::has_attr(f, "time"))
        g.time_s = h5::read_attr_double(f, "time");
    else {
        h5::Handle c = h5::open_group(f, "circles");
        if (h5::has_attr(c, "time"))
            g.time_s = h5::read_attr_double(c, "time");
    }
    return g;
}

void write_grain_snapshot(const std::filesystem::path& path, const GrainState& g) {
    AtomicFile af(path);
    {
        h5::Handle f = h5::create_file(af.temp_path());
        h5::Handle c = h5::open_or_create_group(f, "circles");
        std::vector<double> pos(2 * g.size());
        for (size_t i = 0; i < g.size(); ++i) {
            pos[2 * i] = g.x[i];
            pos[2 * i + 1] = g.y[i];
        }
        h5::write(c, "position", pos, {hsize_t(g.size()), 2}, "m");
        h5::write(c, "radius", g.r, {hsize_t(g.size())}, "m");
        h5::attr(f, "time", g.time_s);
    }
    af.commit();
}

GrainState random_disks(double w, double h, double mean_r, double spread, double target,
                        uint64_t seed, int max_attempts) {
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> ux(0, w), uy(0, h), ur(1 - spread, 1 + spread);
    const double rmax = mean_r * (1 + spread), cell = 2 * rmax;
    const int nx = std::max(1, static_cast<int>(std::ceil(w / cell)));
    const int ny = std::max(1, static_cast<int>(std::ceil(h / cell)));
    std::vector<std::vector<int>> grid(static_cast<size_t>(nx) * ny);
    GrainState g;
    double area = 0;
    int fails = 0;
    while (area < target * w * h && fails < max_attempts) {
        const double r = mean_r * ur(rng), x = ux(rng), y = uy(rng);
        const int ci = std::min(nx - 1, static_cast<int>(x / cell));
        const int cj = std::min(ny - 1, static_cast<int>(y / cell));
        bool ok = true;
        for (int j = std::max(0, cj - 1); ok && j <= std::min(ny - 1, cj + 1); ++j)
            for (int i = std::max(0, ci - 1); ok && i <= std::min(nx - 1, ci + 1); ++i)
                for (int k : grid[static_cast<size_t>(j) * nx + i]) {
                    const double dx = x - g.x[k], dy = y - g.y[k], rr = r + g.r[k];
                    if (dx * dx + dy * dy < rr * rr) {
                        ok = false;
                        break;
                    }
                }
        if (!ok) {
            ++fails;
            continue;
        }
        fails = 0;
        grid[static_cast<size_t>(cj) * nx + ci].push_back(static_cast<int>(g.size()));
        g.x.push_back(x);
        g.y.push_back(y);
        g.r.push_back(r);
        area += M_PI * r * r;
    }
    return g;
}

GrainState displaced(const GrainState& g,
                     const std::function<void(double, double, double&, double&)>& disp) {
    GrainState o = g;
    for (size_t i = 0; i < g.size(); ++i) {
        double dx = 0, dy = 0;
        disp(g.x[i], g.y[i], dx, dy);
        o.x[i] += dx;
        o.y[i] += dy;
    }
    return o;
}

} // namespace mush::analysis

#include "dic/dic_field.hpp"

#include "common/error.hpp"
#include "common/run_directory.hpp"

#include <algorithm>
#include <fstream>
#include <map>
#include <numeric>
#include <sstream>

#include <cmath>
#include <cstdio>
#include <string>

namespace mush::analysis {

std::string dic_csv(const DicField& f) {
    std::string out = "x,y,u,v,exx,eyy,exy,quality\n";
    out.reserve(out.size() + f.size() * 96);
    char line[256];
    for (int j = 0; j < f.ny; ++j)
        for (int i = 0; i < f.nx; ++i) {
            const size_t k = f.index(i, j);
            std::snprintf(line, sizeof line, "%d,%d,%.6f,%.6f,%.7g,%.7g,%.7g,%.5f\n", f.x(i),
                          f.y(j), f.u[k], f.v[k], f.exx[k], f.eyy[k], f.exy[k], f.quality[k]);
            out += line;
        }
    return out;
}

void write_dic_csv(const std::filesystem::path& path, const DicField& f) {
    write_file_atomic(path, dic_csv(f));
}

namespace {
std::string cell_pair(const std::vector<double>& v) {
    std::ostringstream o;
    o << "(" << v[0] << ", " << v[1] << ")";
    return o.str();
}
} // namespace

DicField read_dic_csv(const std::filesystem::path& path) {
    std::ifstream in(path);
    if (!in)
        throw InputError("cannot read DIC CSV '" + path.string() + "'");
    std::string line;
    std::getline(in, line);
    if (line.rfind("x,y,u,v,exx,eyy,exy,quality", 0) != 0)
        throw InputError("'" + path.string() + "': header '" + line +
                         "', expected x,y,u,v,exx,eyy,exy,quality");
    struct Row {
        int x, y;
        double v[6];
    };
    std::vector<Row> rows;
    int ln = 1;
    while (std::getline(in, line)) {
        ++ln;
        if (line.empty())
            continue;
        std::stringstream ss(line);
        std::string cell;
        std::vector<double> v;
        while (std::getline(ss, cell, ',')) {
            // "nan" parses to NaN (a point without a correlation); an empty or non-numeric
            // cell is an error, not a zero displacement.
            const char* begin = cell.c_str();
            char* end = nullptr;
            const double x = std::strtod(begin, &end);
            while (end && (*end == ' ' || *end == '\t' || *end == '\r'))
                ++end;
            if (end == begin || *end != '\0')
                throw InputError("'" + path.string() + "' line " + std::to_string(ln) +
                                 ", column " + std::to_string(v.size() + 1) + ": '" + cell +
                                 "' is not a number");
            v.push_back(x);
        }
        if (v.size() != 8)
            throw InputError("'" + path.string() + "' line " + std::to_string(ln) + ": " +
                             std::to_string(v.size()) + " columns, expected 8");
        if (!(std::isfinite(v[0]) && std::isfinite(v[1])) || v[0] != std::floor(v[0]) ||
            v[1] != std::floor(v[1]) || std::abs(v[0]) > 1e9 || std::abs(v[1]) > 1e9)
            throw InputError("'" + path.string() + "' line " + std::to_string(ln) +
                             ": the point's x and y must be whole pixels, got " + cell_pair(v));
        rows.push_back({static_cast<int>(v[0]), static_cast<int>(v[1]),
                        {v[2], v[3], v[4], v[5], v[6], v[7]}});
    }
    if (rows.empty())
        throw InputError("'" + path.string() + "' holds no DIC points");
    std::vector<int> xs, ys;
    for (const auto& r : rows) {
        xs.push_back(r.x);
        ys.push_back(r.y);
    }
    std::sort(xs.begin(), xs.end());
    xs.erase(std::unique(xs.begin(), xs.end()), xs.end());
    std::sort(ys.begin(), ys.end());
    ys.erase(std::unique(ys.begin(), ys.end()), ys.end());
    // The grid's pitch is the largest that divides every gap between the coordinates present:
    // an export that left out invalid points or whole columns still has its grid (the points
    // left out stay NaN: not valid).
    const auto pitch = [](const std::vector<int>& c) {
        int g = 0;
        for (size_t k = 1; k < c.size(); ++k)
            g = std::gcd(g, c[k] - c[k - 1]);
        return g;
    };
    DicField f;
    f.x0 = xs.front();
    f.y0 = ys.front();
    f.step = xs.size() > 1 ? pitch(xs) : 1;
    f.step_y = ys.size() > 1 ? pitch(ys) : f.step;
    const long nx = (static_cast<long>(xs.back()) - f.x0) / f.step + 1,
               ny = (static_cast<long>(ys.back()) - f.y0) / f.step_y + 1;
    if (nx * ny > 100'000'000L)
        throw InputError("'" + path.string() + "': the points span a grid of " +
                         std::to_string(nx) + " x " + std::to_string(ny) + " at a pitch of " +
                         std::to_string(f.step) + " x " + std::to_string(f.step_y) +
                         " px, too many for a DIC field");
    f.resize(static_cast<int>(nx), static_cast<int>(ny));
    std::vector<char> seen(f.size(), 0);
    for (const auto& r : rows) {
        const size_t k = f.index((r.x - f.x0) / f.step, (r.y - f.y0) / f.step_y);
        if (seen[k])
            throw InputError("'" + path.string() + "': point (" + std::to_string(r.x) + ", " +
                             std::to_string(r.y) + ") appears twice");
        seen[k] = 1;
        f.u[k] = r.v[0];
        f.v[k] = r.v[1];
        f.exx[k] = r.v[2];
        f.eyy[k] = r.v[3];
        f.exy[k] = r.v[4];
        f.quality[k] = r.v[5];
    }
    return f;
}

std::vector<double> column_mean_u(const DicField& f) {
    std::vector<double> m(f.nx, std::numeric_limits<double>::quiet_NaN());
    for (int i = 0; i < f.nx; ++i) {
        double s = 0;
        int n = 0;
        for (int j = 0; j < f.ny; ++j) {
            const size_t k = f.index(i, j);
            if (f.valid(k)) {
                s += f.u[k];
                ++n;
            }
        }
        if (n)
            m[i] = s / n;
    }
    return m;
}

} // namespace mush::analysis

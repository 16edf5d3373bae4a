#include "dic/dic_field.hpp"

#include "common/run_directory.hpp"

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

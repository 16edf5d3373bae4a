#pragma once
// The result of DIC on a grid of calculation points: displacements (px), rotation-free strains
// and the correlation quality (ZNCC at the solution), in image coordinates of the reference.
#include "dic/warp.hpp"

#include <filesystem>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

namespace mush::analysis {

struct DicField {
    int nx = 0, ny = 0;            // grid points along x and y
    int x0 = 0, y0 = 0, step = 1;  // px: point (i, j) is at (x0 + i step, y0 + j step_y)
    int step_y = 1;
    int subset = 0;
    std::vector<double> u, v;      // px; NaN where the point was rejected
    std::vector<double> exx, eyy, exy; // Biot strain U - I (tensor shear), rotation removed
    std::vector<double> quality;   // ZNCC in [-1, 1]; 0 where no correlation was possible
    std::vector<Warp> warp;        // full shape-function parameters per point
    std::vector<int> iterations;

    void resize(int nx_, int ny_) {
        nx = nx_;
        ny = ny_;
        const size_t n = static_cast<size_t>(nx) * ny;
        const double nan = std::numeric_limits<double>::quiet_NaN();
        u.assign(n, nan);
        v.assign(n, nan);
        exx.assign(n, nan);
        eyy.assign(n, nan);
        exy.assign(n, nan);
        quality.assign(n, 0.0);
        warp.assign(n, Warp{});
        iterations.assign(n, 0);
    }
    size_t size() const { return u.size(); }
    size_t index(int i, int j) const { return static_cast<size_t>(j) * nx + i; }
    int x(int i) const { return x0 + i * step; }
    int y(int j) const { return y0 + j * step_y; }
    bool valid(size_t k) const { return std::isfinite(u[k]) && std::isfinite(v[k]); }
    size_t valid_count() const {
        size_t c = 0;
        for (size_t k = 0; k < size(); ++k)
            c += valid(k);
        return c;
    }
};

// CSV with header x,y,u,v,exx,eyy,exy,quality (pixels, reference image coordinates). Atomic.
void write_dic_csv(const std::filesystem::path& path, const DicField& f);
std::string dic_csv(const DicField& f);

// Reads a CSV written by write_dic_csv (header x,y,u,v,exx,eyy,exy,quality; a regular grid).
// InputError names the file and line when the header, a number or the grid is wrong.
DicField read_dic_csv(const std::filesystem::path& path);

// Mean of u over the valid points of each grid column (the DIC Challenge's column average).
std::vector<double> column_mean_u(const DicField& f);

} // namespace mush::analysis

#include "synth/rasterize.hpp"

#include <algorithm>
#include <cmath>

namespace mush::analysis {
namespace {

constexpr int tile = 16; // px

struct Binned {
    int tx = 0, ty = 0;
    std::vector<std::vector<int>> tiles;
    std::vector<double> cx, cy, r; // px
};

Binned bin(const GrainState& g, const ImagingGeometry& geo) {
    Binned b;
    b.tx = (geo.width + tile - 1) / tile;
    b.ty = (geo.height + tile - 1) / tile;
    b.tiles.resize(static_cast<size_t>(b.tx) * b.ty);
    for (size_t k = 0; k < g.size(); ++k) {
        const double cx = geo.px_x(g.x[k]), cy = geo.px_y(g.y[k]), r = g.r[k] / geo.pixel_size_m;
        b.cx.push_back(cx);
        b.cy.push_back(cy);
        b.r.push_back(r);
        const int i0 = std::max(0, static_cast<int>(std::floor((cx - r - 1) / tile)));
        const int i1 = std::min(b.tx - 1, static_cast<int>(std::floor((cx + r + 1) / tile)));
        const int j0 = std::max(0, static_cast<int>(std::floor((cy - r - 1) / tile)));
        const int j1 = std::min(b.ty - 1, static_cast<int>(std::floor((cy + r + 1) / tile)));
        for (int j = j0; j <= j1; ++j)
            for (int i = i0; i <= i1; ++i)
                b.tiles[static_cast<size_t>(j) * b.tx + i].push_back(static_cast<int>(k));
    }
    return b;
}

// Per pixel: the value of `sample(x, y, candidates)` averaged over the pixel, sub-sampled only
// where a grain edge passes within the pixel.
template <typename Sample>
Image raster(const Binned& b, const ImagingGeometry& geo, Sample sample) {
    Image out(geo.width, geo.height);
    const int s = std::max(1, geo.supersample);
    const double half_diag = 0.7072;
#pragma omp parallel for schedule(dynamic, 4)
    for (int j = 0; j < geo.height; ++j)
        for (int i = 0; i < geo.width; ++i) {
            const auto& cand = b.tiles[static_cast<size_t>(j / tile) * b.tx + i / tile];
            bool edge = false;
            for (int k : cand) {
                const double d = std::hypot(i - b.cx[k], j - b.cy[k]);
                if (std::fabs(d - b.r[k]) < half_diag) {
                    edge = true;
                    break;
                }
            }
            if (!edge) {
                out.at(i, j) = static_cast<float>(sample(double(i), double(j), cand));
                continue;
            }
            double acc = 0;
            for (int sy = 0; sy < s; ++sy)
                for (int sx = 0; sx < s; ++sx)
                    acc += sample(i - 0.5 + (sx + 0.5) / s, j - 0.5 + (sy + 0.5) / s, cand);
            out.at(i, j) = static_cast<float>(acc / (s * s));
        }
    return out;
}

} // namespace

Image grain_coverage(const GrainState& g, const ImagingGeometry& geo) {
    const Binned b = bin(g, geo);
    return raster(b, geo, [&](double x, double y, const std::vector<int>& cand) {
        for (int k : cand) {
            const double dx = x - b.cx[k], dy = y - b.cy[k];
            if (dx * dx + dy * dy < b.r[k] * b.r[k])
                return 1.0;
        }
        return 0.0;
    });
}

Image sphere_path_length(const GrainState& g, const ImagingGeometry& geo, double slab_m) {
    const Binned b = bin(g, geo);
    const double p = geo.pixel_size_m;
    return raster(b, geo, [&](double x, double y, const std::vector<int>& cand) {
        double best = 0;
        for (int k : cand) {
            const double dx = x - b.cx[k], dy = y - b.cy[k];
            const double t = b.r[k] * b.r[k] - dx * dx - dy * dy;
            if (t > 0)
                best = std::max(best, 2 * std::sqrt(t) * p);
        }
        return std::min(best, slab_m);
    });
}

Image grain_speckle(const GrainState& g, const ImagingGeometry& geo, const std::vector<float>& grey,
                    float background) {
    const Binned b = bin(g, geo);
    return raster(b, geo, [&](double x, double y, const std::vector<int>& cand) {
        for (int k : cand) {
            const double dx = x - b.cx[k], dy = y - b.cy[k];
            if (dx * dx + dy * dy < b.r[k] * b.r[k])
                return double(grey[k]);
        }
        return double(background);
    });
}

} // namespace mush::analysis

#include "image/filters.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace mush::analysis {
namespace {

// Summed-area table with a zero row/column in front: S[(y+1)*(w+1) + x+1] = sum over [0..y]x[0..x].
std::vector<double> integral(const Image& in, const std::vector<uint8_t>* valid, bool count) {
    const int w = in.width, h = in.height;
    std::vector<double> s(static_cast<size_t>(w + 1) * (h + 1), 0.0);
    for (int y = 0; y < h; ++y) {
        double run = 0;
        for (int x = 0; x < w; ++x) {
            const size_t i = static_cast<size_t>(y) * w + x;
            const bool ok = !valid || (*valid)[i];
            run += ok ? (count ? 1.0 : double(in.pixels[i])) : 0.0;
            s[static_cast<size_t>(y + 1) * (w + 1) + x + 1] =
                s[static_cast<size_t>(y) * (w + 1) + x + 1] + run;
        }
    }
    return s;
}

double window_sum(const std::vector<double>& s, int w, int x0, int y0, int x1, int y1) {
    // inclusive [x0, x1] x [y0, y1]
    const size_t W = static_cast<size_t>(w + 1);
    return s[(y1 + 1) * W + x1 + 1] - s[y0 * W + x1 + 1] - s[(y1 + 1) * W + x0] + s[y0 * W + x0];
}

} // namespace

Image box_mean(const Image& in, int hw) {
    const int w = in.width, h = in.height;
    auto s = integral(in, nullptr, false);
    Image out(w, h);
#pragma omp parallel for schedule(static)
    for (int y = 0; y < h; ++y) {
        const int y0 = std::max(0, y - hw), y1 = std::min(h - 1, y + hw);
        for (int x = 0; x < w; ++x) {
            const int x0 = std::max(0, x - hw), x1 = std::min(w - 1, x + hw);
            const double n = double(x1 - x0 + 1) * (y1 - y0 + 1);
            out.at(x, y) = static_cast<float>(window_sum(s, w, x0, y0, x1, y1) / n);
        }
    }
    return out;
}

Image masked_box_mean(const Image& in, const std::vector<uint8_t>& valid, int hw) {
    const int w = in.width, h = in.height;
    auto s = integral(in, &valid, false);
    auto c = integral(in, &valid, true);
    Image out(w, h);
#pragma omp parallel for schedule(static)
    for (int y = 0; y < h; ++y) {
        const int y0 = std::max(0, y - hw), y1 = std::min(h - 1, y + hw);
        for (int x = 0; x < w; ++x) {
            const int x0 = std::max(0, x - hw), x1 = std::min(w - 1, x + hw);
            const double n = window_sum(c, w, x0, y0, x1, y1);
            out.at(x, y) = n > 0.5 ? static_cast<float>(window_sum(s, w, x0, y0, x1, y1) / n)
                                   : std::numeric_limits<float>::quiet_NaN();
        }
    }
    return out;
}

Image gaussian_blur(const Image& in, double sigma) {
    if (sigma <= 0)
        return in;
    const int r = std::max(1, static_cast<int>(std::ceil(4 * sigma)));
    std::vector<float> k(2 * r + 1);
    double sum = 0;
    for (int i = -r; i <= r; ++i)
        sum += k[i + r] = static_cast<float>(std::exp(-0.5 * i * i / (sigma * sigma)));
    for (auto& v : k)
        v = static_cast<float>(v / sum);
    const int w = in.width, h = in.height;
    Image tmp(w, h), out(w, h);
#pragma omp parallel for schedule(static)
    for (int y = 0; y < h; ++y) {
        const float* src = in.row(y);
        float* dst = tmp.row(y);
        for (int x = 0; x < w; ++x) {
            float acc = 0;
            for (int i = -r; i <= r; ++i)
                acc += k[i + r] * src[std::clamp(x + i, 0, w - 1)];
            dst[x] = acc;
        }
    }
#pragma omp parallel for schedule(static)
    for (int y = 0; y < h; ++y) {
        float* dst = out.row(y);
        for (int x = 0; x < w; ++x)
            dst[x] = 0;
        for (int i = -r; i <= r; ++i) {
            const float* src = tmp.row(std::clamp(y + i, 0, h - 1));
            const float kk = k[i + r];
            for (int x = 0; x < w; ++x)
                dst[x] += kk * src[x];
        }
    }
    return out;
}

Image median3x3(const Image& in) {
    const int w = in.width, h = in.height;
    Image out(w, h);
#pragma omp parallel for schedule(static)
    for (int y = 0; y < h; ++y) {
        float v[9];
        for (int x = 0; x < w; ++x) {
            int n = 0;
            for (int dy = -1; dy <= 1; ++dy)
                for (int dx = -1; dx <= 1; ++dx) {
                    const int xx = x + dx, yy = y + dy;
                    if (xx >= 0 && yy >= 0 && xx < w && yy < h)
                        v[n++] = in.at(xx, yy);
                }
            std::nth_element(v, v + n / 2, v + n);
            out.at(x, y) = v[n / 2];
        }
    }
    return out;
}

Image mean3x3(const Image& in) { return box_mean(in, 1); }

} // namespace mush::analysis

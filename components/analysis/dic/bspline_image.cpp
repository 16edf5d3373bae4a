#include "dic/bspline_image.hpp"

#include <algorithm>

namespace mush::analysis {
namespace {

// In-place cubic B-spline prefilter of one line with mirror (whole-sample symmetric) boundaries.
void prefilter_line(double* s, int n) {
    if (n < 2)
        return;
    const double z = std::sqrt(3.0) - 2.0;
    const double lambda = (1 - z) * (1 - 1 / z);
    for (int k = 0; k < n; ++k)
        s[k] *= lambda;
    // Causal initialisation: truncated sum over the mirrored signal (z^k < 1e-12 after 22 terms).
    const int horizon = std::min(n, 24);
    double zk = z, sum = s[0];
    for (int k = 1; k < horizon; ++k) {
        sum += zk * s[k];
        zk *= z;
    }
    s[0] = sum;
    for (int k = 1; k < n; ++k)
        s[k] += z * s[k - 1];
    s[n - 1] = (z / (z * z - 1)) * (s[n - 1] + z * s[n - 2]);
    for (int k = n - 2; k >= 0; --k)
        s[k] = z * (s[k + 1] - s[k]);
}

int mirror(int i, int n) {
    if (n == 1)
        return 0;
    const int period = 2 * (n - 1);
    i = ((i % period) + period) % period;
    return i < n ? i : period - i;
}

} // namespace

BSplineImage::BSplineImage(const Image& im) : w_(im.width), h_(im.height) {
    std::vector<double> c(im.pixels.begin(), im.pixels.end());
#pragma omp parallel for schedule(static)
    for (int y = 0; y < h_; ++y)
        prefilter_line(c.data() + static_cast<size_t>(y) * w_, w_);
#pragma omp parallel
    {
        std::vector<double> col(h_);
#pragma omp for schedule(static)
        for (int x = 0; x < w_; ++x) {
            for (int y = 0; y < h_; ++y)
                col[y] = c[static_cast<size_t>(y) * w_ + x];
            prefilter_line(col.data(), h_);
            for (int y = 0; y < h_; ++y)
                c[static_cast<size_t>(y) * w_ + x] = col[y];
        }
    }
    stride_ = w_ + 2 * pad_;
    c_.assign(static_cast<size_t>(stride_) * (h_ + 2 * pad_), 0.0f);
    for (int y = -pad_; y < h_ + pad_; ++y)
        for (int x = -pad_; x < w_ + pad_; ++x)
            c_[static_cast<size_t>(y + pad_) * stride_ + x + pad_] = static_cast<float>(
                c[static_cast<size_t>(mirror(y, h_)) * w_ + mirror(x, w_)]);
}

void BSplineImage::value_gradient(float x, float y, float& v, float& gx, float& gy) const {
    const float fx = std::floor(x), fy = std::floor(y);
    const int ix = static_cast<int>(fx), iy = static_cast<int>(fy);
    float wx[4], wy[4], dx[4], dy[4];
    weights(x - fx, wx);
    weights(y - fy, wy);
    derivative_weights(x - fx, dx);
    derivative_weights(y - fy, dy);
    const float* c = coef(ix - 1, iy - 1);
    v = gx = gy = 0;
    for (int m = 0; m < 4; ++m, c += stride_) {
        const float r = wx[0] * c[0] + wx[1] * c[1] + wx[2] * c[2] + wx[3] * c[3];
        const float rd = dx[0] * c[0] + dx[1] * c[1] + dx[2] * c[2] + dx[3] * c[3];
        v += wy[m] * r;
        gx += wy[m] * rd;
        gy += dy[m] * r;
    }
}

} // namespace mush::analysis

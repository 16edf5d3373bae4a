#include "dic/bspline_image.hpp"

#include <algorithm>
#include <omp.h>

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
    // Along y the same recursion runs on whole rows at once (cache-friendly, vectorised over x).
    if (h_ >= 2) {
        const double z = std::sqrt(3.0) - 2.0, lambda = (1 - z) * (1 - 1 / z);
        const size_t W = static_cast<size_t>(w_);
        auto row = [&](int y) { return c.data() + static_cast<size_t>(y) * W; };
        for (double& v : c)
            v *= lambda;
        const int horizon = std::min(h_, 24);
#pragma omp parallel
        {
        // Each thread filters its own band of columns [xa, xb).
        const size_t nt = static_cast<size_t>(omp_get_num_threads());
        const size_t t = static_cast<size_t>(omp_get_thread_num());
        const size_t xa = W * t / nt, xb = W * (t + 1) / nt;
        {
            double* r0 = row(0);
            double zk = z;
            for (int k = 1; k < horizon; ++k, zk *= z) {
                const double* rk = row(k);
                for (size_t x = xa; x < xb; ++x)
                    r0[x] += zk * rk[x];
            }
        }
        for (int y = 1; y < h_; ++y) {
            double* r = row(y);
            const double* p = row(y - 1);
            for (size_t x = xa; x < xb; ++x)
                r[x] += z * p[x];
        }
        {
            double* r = row(h_ - 1);
            const double* p = row(h_ - 2);
            for (size_t x = xa; x < xb; ++x)
                r[x] = (z / (z * z - 1)) * (r[x] + z * p[x]);
        }
        for (int y = h_ - 2; y >= 0; --y) {
            double* r = row(y);
            const double* n = row(y + 1);
            for (size_t x = xa; x < xb; ++x)
                r[x] = z * (n[x] - r[x]);
        }
        } // omp parallel
    }
    stride_ = w_ + 2 * pad_;
    c_.assign(static_cast<size_t>(stride_) * (h_ + 2 * pad_), 0.0f);
    for (int y = -pad_; y < h_ + pad_; ++y)
        for (int x = -pad_; x < w_ + pad_; ++x)
            c_[static_cast<size_t>(y + pad_) * stride_ + x + pad_] = static_cast<float>(
                c[static_cast<size_t>(mirror(y, h_)) * w_ + mirror(x, w_)]);
}

void BSplineImage::values_along_line(int cx, int cy, float rx0, float ry0, float ax, float ay,
                                     int n, float* out, float* scratch) const {
    float* wx = scratch;          // 4 n: x weights, sample-major in 4 planes
    float* wy = scratch + 4 * n;  // 4 n
    int* off = reinterpret_cast<int*>(scratch + 8 * n); // n: coefficient offsets
    const int base = (cy + pad_ - 1) * stride_ + (cx + pad_ - 1);
    for (int k = 0; k < n; ++k) {
        const float rx = rx0 + ax * k, ry = ry0 + ay * k;
        const float fx = std::floor(rx), fy = std::floor(ry);
        const float tx = rx - fx, ty = ry - fy;
        const float sx = 1.0f - tx, sy = 1.0f - ty;
        const float tx2 = tx * tx, ty2 = ty * ty;
        wx[k] = sx * sx * sx * (1.0f / 6.0f);
        wx[n + k] = (3.0f * tx2 * tx - 6.0f * tx2 + 4.0f) * (1.0f / 6.0f);
        wx[2 * n + k] = (-3.0f * tx2 * tx + 3.0f * tx2 + 3.0f * tx + 1.0f) * (1.0f / 6.0f);
        wx[3 * n + k] = tx2 * tx * (1.0f / 6.0f);
        wy[k] = sy * sy * sy * (1.0f / 6.0f);
        wy[n + k] = (3.0f * ty2 * ty - 6.0f * ty2 + 4.0f) * (1.0f / 6.0f);
        wy[2 * n + k] = (-3.0f * ty2 * ty + 3.0f * ty2 + 3.0f * ty + 1.0f) * (1.0f / 6.0f);
        wy[3 * n + k] = ty2 * ty * (1.0f / 6.0f);
        off[k] = base + static_cast<int>(fy) * stride_ + static_cast<int>(fx);
    }
    const float* cf = c_.data();
    for (int k = 0; k < n; ++k) {
        const float* c = cf + off[k];
        const float x0 = wx[k], x1 = wx[n + k], x2 = wx[2 * n + k], x3 = wx[3 * n + k];
        const float r0 = x0 * c[0] + x1 * c[1] + x2 * c[2] + x3 * c[3];
        c += stride_;
        const float r1 = x0 * c[0] + x1 * c[1] + x2 * c[2] + x3 * c[3];
        c += stride_;
        const float r2 = x0 * c[0] + x1 * c[1] + x2 * c[2] + x3 * c[3];
        c += stride_;
        const float r3 = x0 * c[0] + x1 * c[1] + x2 * c[2] + x3 * c[3];
        out[k] = wy[k] * r0 + wy[n + k] * r1 + wy[2 * n + k] * r2 + wy[3 * n + k] * r3;
    }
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

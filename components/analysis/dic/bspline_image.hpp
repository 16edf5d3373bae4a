#pragma once
// Bicubic B-spline interpolant of an image (Unser's recursive prefilter, mirror boundaries). The
// prefilter makes the spline pass through every pixel value, so it interpolates exactly at
// integer positions and carries much less phase bias at sub-pixel shifts than bicubic convolution
// (the bias that dominates sub-pixel DIC error).
#include "image/image.hpp"

#include <cmath>
#include <vector>

namespace mush::analysis {

class BSplineImage {
  public:
    BSplineImage() = default;
    explicit BSplineImage(const Image& im);

    int width() const { return w_; }
    int height() const { return h_; }
    // True when the 4x4 support of (x, y) lies inside the (mirror-padded) coefficient array and
    // (x, y) is inside [0, w-1] x [0, h-1].
    bool inside(double x, double y) const {
        return x >= 0 && y >= 0 && x <= w_ - 1 && y <= h_ - 1;
    }
    // Value at (x, y) in pixel coordinates (pixel centres at integers). (x, y) must be inside().
    float value(double x, double y) const {
        const double fx = std::floor(x), fy = std::floor(y);
        const int ix = static_cast<int>(fx), iy = static_cast<int>(fy);
        float wx[4], wy[4];
        weights(static_cast<float>(x - fx), wx);
        weights(static_cast<float>(y - fy), wy);
        const float* c = coef(ix - 1, iy - 1);
        float acc = 0;
        for (int m = 0; m < 4; ++m, c += stride_)
            acc += wy[m] * (wx[0] * c[0] + wx[1] * c[1] + wx[2] * c[2] + wx[3] * c[3]);
        return acc;
    }
    // Value at (cx + rx, cy + ry) for an integer base (cx, cy) and a small float offset: keeps
    // sub-pixel resolution without double arithmetic in the hot loop.
    float value_relative(int cx, int cy, float rx, float ry) const {
        const float fx = std::floor(rx), fy = std::floor(ry);
        float wx[4], wy[4];
        weights(rx - fx, wx);
        weights(ry - fy, wy);
        const float* c = coef(cx + static_cast<int>(fx) - 1, cy + static_cast<int>(fy) - 1);
        float acc = 0;
        for (int m = 0; m < 4; ++m, c += stride_)
            acc += wy[m] * (wx[0] * c[0] + wx[1] * c[1] + wx[2] * c[2] + wx[3] * c[3]);
        return acc;
    }
    // Values along a line of n samples at (cx + rx0 + ax k, cy + ry0 + ay k), k = 0..n-1, into
    // out[]. Split in a vectorisable weight stage and a gather stage (`scratch` >= 10 n floats).
    void values_along_line(int cx, int cy, float rx0, float ry0, float ax, float ay, int n,
                           float* out, float* scratch) const;
    // Value and gradient (d/dx, d/dy) at (x, y).
    void value_gradient(float x, float y, float& v, float& gx, float& gy) const;

    static void weights(float t, float w[4]) {
        const float t2 = t * t, t3 = t2 * t, s = 1.0f - t;
        w[0] = s * s * s * (1.0f / 6.0f);
        w[1] = (3.0f * t3 - 6.0f * t2 + 4.0f) * (1.0f / 6.0f);
        w[2] = (-3.0f * t3 + 3.0f * t2 + 3.0f * t + 1.0f) * (1.0f / 6.0f);
        w[3] = t3 * (1.0f / 6.0f);
    }
    static void derivative_weights(float t, float d[4]) {
        const float t2 = t * t, s = 1.0f - t;
        d[0] = -0.5f * s * s;
        d[1] = 1.5f * t2 - 2.0f * t;
        d[2] = -1.5f * t2 + t + 0.5f;
        d[3] = 0.5f * t2;
    }

  private:
    static constexpr int pad_ = 3;
    const float* coef(int x, int y) const {
        return c_.data() + static_cast<size_t>(y + pad_) * stride_ + (x + pad_);
    }
    int w_ = 0, h_ = 0, stride_ = 0;
    std::vector<float> c_;
};

} // namespace mush::analysis

#include "xip/rolling_ball.hpp"

#include "image/filters.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace mush::analysis {
namespace {

RollingBall build(double radius, int shrink, int arc_trim_percent) {
    RollingBall b;
    b.shrink_factor = shrink;
    double small = radius / shrink;
    if (small < 1)
        small = 1;
    const double rsq = small * small;
    const int xtrim = static_cast<int>(arc_trim_percent * small) / 100;
    const int half = static_cast<int>(std::lround(small - xtrim));
    b.width = 2 * half + 1;
    b.z.resize(static_cast<size_t>(b.width) * b.width);
    for (int y = 0, p = 0; y < b.width; ++y)
        for (int x = 0; x < b.width; ++x, ++p) {
            const double xv = x - half, yv = y - half;
            const double t = rsq - xv * xv - yv * yv;
            b.z[p] = t > 0 ? static_cast<float>(std::sqrt(t)) : 0.0f;
        }
    return b;
}

// Minimum over shrink x shrink blocks (ImageJ's shrinkImage).
Image shrink_min(const Image& in, int s) {
    const int w = (in.width + s - 1) / s, h = (in.height + s - 1) / s;
    Image out(w, h, std::numeric_limits<float>::max());
    for (int y = 0; y < in.height; ++y)
        for (int x = 0; x < in.width; ++x) {
            float& o = out.at(x / s, y / s);
            o = std::min(o, in.at(x, y));
        }
    return out;
}

// Bilinear interpolation between block centres back to full size (edges extrapolated flat).
Image enlarge(const Image& small, int s, int w, int h) {
    Image out(w, h);
    auto coord = [s](int x, int n, int& i0, float& t) {
        const float c = (x + 0.5f) / s - 0.5f;
        if (c <= 0) {
            i0 = 0;
            t = 0;
        } else if (c >= n - 1) {
            i0 = std::max(0, n - 2);
            t = n > 1 ? 1.0f : 0.0f;
        } else {
            i0 = static_cast<int>(c);
            t = c - i0;
        }
    };
#pragma omp parallel for schedule(static)
    for (int y = 0; y < h; ++y) {
        int j0;
        float ty;
        coord(y, small.height, j0, ty);
        const int j1 = std::min(j0 + 1, small.height - 1);
        for (int x = 0; x < w; ++x) {
            int i0;
            float tx;
            coord(x, small.width, i0, tx);
            const int i1 = std::min(i0 + 1, small.width - 1);
            out.at(x, y) = (1 - ty) * ((1 - tx) * small.at(i0, j0) + tx * small.at(i1, j0)) +
                           ty * ((1 - tx) * small.at(i0, j1) + tx * small.at(i1, j1));
        }
    }
    return out;
}

Image invert(const Image& in, float top) {
    Image out = in;
    for (float& v : out.pixels)
        v = top - v;
    return out;
}

Image background(const Image& in, const RollingBallOptions& o) {
    const RollingBall ball = o.shrink ? RollingBall::imagej(o.radius_px)
                                      : build(o.radius_px, 1, o.radius_px <= 10 ? 24 : 24);
    const Image smooth = o.presmooth ? mean3x3(in) : in;
    if (ball.shrink_factor == 1)
        return roll_ball(smooth, ball);
    const Image small = roll_ball(shrink_min(smooth, ball.shrink_factor), ball);
    return enlarge(small, ball.shrink_factor, in.width, in.height);
}

} // namespace

RollingBall RollingBall::imagej(double radius) {
    if (radius <= 10)
        return build(radius, 1, 24);
    if (radius <= 30)
        return build(radius, 2, 24);
    if (radius <= 100)
        return build(radius, 4, 32);
    return build(radius, 8, 40);
}

RollingBall RollingBall::exact(double radius) { return build(radius, 1, 0); }

Image roll_ball(const Image& in, const RollingBall& ball) {
    const int w = in.width, h = in.height, bw = ball.width, r = bw / 2;
    const float inf = std::numeric_limits<float>::infinity();
    // Padded image (+inf outside: excluded from the minimum) and the eroded surface E over the
    // extended domain of ball centres [-r, w + r) x [-r, h + r).
    const int pw = w + 4 * r, ph = h + 4 * r; // image padded by 2r on each side
    std::vector<float> pad(static_cast<size_t>(pw) * ph, inf);
    for (int y = 0; y < h; ++y)
        std::copy(in.row(y), in.row(y) + w, pad.begin() + static_cast<size_t>(y + 2 * r) * pw + 2 * r);
    const int ew = w + 2 * r, eh = h + 2 * r;
    std::vector<float> ero(static_cast<size_t>(ew) * eh, inf);
#pragma omp parallel for schedule(static)
    for (int cy = 0; cy < eh; ++cy) {
        float* e = ero.data() + static_cast<size_t>(cy) * ew;
        // centre (cx - r, cy - r) in image coordinates; patch row dy covers image row cy-2r+dy,
        // i.e. padded row cy + dy.
        for (int dy = 0; dy < bw; ++dy) {
            const float* prow = pad.data() + static_cast<size_t>(cy + dy) * pw;
            const float* zrow = ball.z.data() + static_cast<size_t>(dy) * bw;
            for (int dx = 0; dx < bw; ++dx) {
                const float zv = zrow[dx];
                const float* p = prow + dx;
                for (int cx = 0; cx < ew; ++cx)
                    e[cx] = std::min(e[cx], p[cx] - zv);
            }
        }
    }
    Image out(w, h, -inf);
#pragma omp parallel for schedule(static)
    for (int y = 0; y < h; ++y) {
        float* o = out.row(y);
        // Centres within the patch of pixel y: eroded rows y .. y + 2r (extended coordinates).
        for (int dy = 0; dy < bw; ++dy) {
            const float* erow = ero.data() + static_cast<size_t>(y + dy) * ew;
            const float* zrow = ball.z.data() + static_cast<size_t>(bw - 1 - dy) * bw;
            for (int dx = 0; dx < bw; ++dx) {
                const float zv = zrow[bw - 1 - dx];
                const float* e = erow + dx;
                for (int x = 0; x < w; ++x)
                    o[x] = std::max(o[x], e[x] + zv);
            }
        }
    }
    return out;
}

Image roll_ball_brute_force(const Image& in, const RollingBall& ball) {
    const int w = in.width, h = in.height, bw = ball.width, r = bw / 2;
    Image out(w, h);
    for (int py = 0; py < h; ++py)
        for (int px = 0; px < w; ++px) {
            float best = -std::numeric_limits<float>::infinity();
            for (int cy = py - r; cy <= py + r; ++cy)
                for (int cx = px - r; cx <= px + r; ++cx) {
                    // Highest position of the ball centred at (cx, cy) below the surface.
                    float zmin = std::numeric_limits<float>::infinity();
                    for (int qy = cy - r; qy <= cy + r; ++qy)
                        for (int qx = cx - r; qx <= cx + r; ++qx) {
                            if (qx < 0 || qy < 0 || qx >= w || qy >= h)
                                continue;
                            zmin = std::min(zmin, in.at(qx, qy) - ball.z[(qy - cy + r) * bw +
                                                                       (qx - cx + r)]);
                        }
                    best = std::max(best, zmin + ball.z[(py - cy + r) * bw + (px - cx + r)]);
                }
            out.at(px, py) = best;
        }
    return out;
}

Image rolling_ball_min(const Image& in, const RollingBallOptions& o) { return background(in, o); }

Image rolling_ball_max(const Image& in, const RollingBallOptions& o) {
    float top = -std::numeric_limits<float>::infinity();
    for (float v : in.pixels)
        top = std::max(top, v);
    return invert(background(invert(in, top), o), top);
}

} // namespace mush::analysis

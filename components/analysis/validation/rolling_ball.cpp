// imaging.rolling_ball: the two-pass rolling ball used by XIP equals the rolling ball evaluated
// from its definition (every ball position under the surface, highest point under each pixel)
// on small images: speckle, noise and a radiograph-like grain image, ball from below and above.
#include "validation/cases.hpp"
#include "xip/rolling_ball.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>

namespace mush::analysis::validation_cases {
namespace {

Image test_image(int kind, int w, int h, unsigned seed) {
    std::mt19937 rng(seed);
    std::normal_distribution<float> noise(0.f, 1.f);
    std::uniform_real_distribution<float> uni(0.f, 1.f);
    Image im(w, h);
    if (kind == 0) { // white noise, 16-bit-like counts
        for (float& v : im.pixels)
            v = 20000.f + 3000.f * noise(rng);
    } else { // bright disks (grains) on a sloping dark background with noise
        std::vector<float> cx, cy, cr;
        for (int k = 0; k < 12; ++k) {
            cx.push_back(uni(rng) * w);
            cy.push_back(uni(rng) * h);
            cr.push_back(2.f + 5.f * uni(rng));
        }
        for (int y = 0; y < h; ++y)
            for (int x = 0; x < w; ++x) {
                float v = 100.f + 2.f * x + 1.f * y + 4.f * noise(rng);
                for (size_t k = 0; k < cx.size(); ++k)
                    if ((x - cx[k]) * (x - cx[k]) + (y - cy[k]) * (y - cy[k]) < cr[k] * cr[k])
                        v += 60.f;
                im.at(x, y) = v;
            }
    }
    return im;
}

Image invert(const Image& in) {
    Image o = in;
    for (float& v : o.pixels)
        v = -v;
    return o;
}

} // namespace

mush::validation::Case rolling_ball() {
    return {"imaging.rolling_ball",
            "rolling-ball min/max images equal a brute-force rolling ball on small images",
            [] {
                using mush::validation::Metric;
                double worst = 0;
                int cases = 0;
                for (int kind = 0; kind < 2; ++kind)
                    for (double radius : {3.0, 6.5, 10.0})
                        for (int from_above = 0; from_above < 2; ++from_above) {
                            const Image im = test_image(kind, 41, 29, 17u + kind);
                            const RollingBall ball = RollingBall::imagej(radius);
                            const Image src = from_above ? invert(im) : im;
                            const Image fast = roll_ball(src, ball);
                            const Image ref = roll_ball_brute_force(src, ball);
                            // Public entry point with ImageJ's pre-smoothing off: same result.
                            RollingBallOptions o;
                            o.radius_px = radius;
                            o.presmooth = false;
                            const Image api = from_above ? rolling_ball_max(im, o)
                                                         : rolling_ball_min(im, o);
                            for (size_t i = 0; i < ref.size(); ++i) {
                                const double r = from_above ? -ref.pixels[i] : ref.pixels[i];
                                worst = std::max(worst,
                                                 double(std::fabs(fast.pixels[i] - ref.pixels[i])));
                                worst = std::max(worst, std::fabs(api.pixels[i] - r) /
                                                            std::max(1.0, std::fabs(r)) * 1.0);
                            }
                            ++cases;
                        }
                mush::validation::CaseResult res;
                res.metrics.push_back(Metric::at_most("max |fast - brute force|", worst, 1e-3,
                                                      "grey"));
                // The background never exceeds the image (from below) by construction.
                const Image im = test_image(1, 41, 29, 5);
                RollingBallOptions o;
                o.radius_px = 8;
                o.presmooth = false;
                const Image mn = rolling_ball_min(im, o), mx = rolling_ball_max(im, o);
                double above = 0, below = 0;
                for (size_t i = 0; i < im.size(); ++i) {
                    above = std::max(above, double(mn.pixels[i] - im.pixels[i]));
                    below = std::max(below, double(im.pixels[i] - mx.pixels[i]));
                }
                res.metrics.push_back(Metric::at_most("min image above image", above, 1e-3, "grey"));
                res.metrics.push_back(Metric::at_most("max image below image", below, 1e-3, "grey"));
                char b[160];
                std::snprintf(b, sizeof b,
                              "%d image/radius/direction combinations, radii 3-10 px (ImageJ uses "
                              "no shrinking up to 10 px), 41x29 px",
                              cases);
                res.notes.push_back(b);
                return res;
            }};
}

} // namespace mush::analysis::validation_cases

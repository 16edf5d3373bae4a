#pragma once
// Rolling-ball minimum and maximum images (Sternberg 1983) as ImageJ's "Subtract Background"
// computes them (ij/plugin/filter/BackgroundSubtracter.java): optional 3x3 mean pre-smoothing,
// for radii > 10 px shrinking by the minimum over 2x2 / 4x4 / 8x8 blocks, a ball of radius
// r / shrink trimmed by ImageJ's arc percentages, rolled over the (extended) image domain, i.e. a
// grey-scale opening with the ball as non-flat structuring element, then bilinear enlargement.
// The ball's height is in grey-value units, so a ball acts on raw detector counts as in ImageJ.
// The maximum image is the same with the image inverted ("light background").
#include "image/image.hpp"

#include <vector>

namespace mush::analysis {

struct RollingBall {
    int shrink_factor = 1;
    int width = 1;        // side of the (square) ball patch, odd
    std::vector<float> z; // ball height over the patch, width x width
    // ImageJ's ball for `radius` px (shrink factor and trimming as ImageJ chooses them).
    static RollingBall imagej(double radius);
    // An untrimmed, unshrunk ball (for tests and small radii).
    static RollingBall exact(double radius);
};

struct RollingBallOptions {
    double radius_px = 50;
    bool presmooth = true;  // ImageJ default ("disable smoothing" unchecked)
    bool shrink = true;     // ImageJ shrinks for radius > 10 px
};

// Background from below (local minimum image).
Image rolling_ball_min(const Image& in, const RollingBallOptions& o);
// Background from above (local maximum image).
Image rolling_ball_max(const Image& in, const RollingBallOptions& o);

// The grey-scale opening by `ball` on the image as given (no smoothing, no shrinking), by the
// two-pass erosion/dilation used above.
Image roll_ball(const Image& in, const RollingBall& ball);
// The same opening evaluated straight from its definition, O(N w^4): for tests only.
Image roll_ball_brute_force(const Image& in, const RollingBall& ball);

} // namespace mush::analysis

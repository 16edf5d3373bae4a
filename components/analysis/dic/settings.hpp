#pragma once
// Settings of subset-based DIC. Sizes follow the paper when derived from a grain size: subset the
// nearest odd integer of sqrt(10) d, step the nearest integer of sqrt(10) d / 4 (Table 2).
#include <cmath>

namespace mush::analysis {

struct DicSettings {
    int subset = 35;                // px, odd side of the square subset
    int step = 25;                  // px between calculation points
    int search_radius = 16;         // px, integer ZNCC search around the guess (seed, fallback)
    int max_iterations = 50;        // Gauss-Newton iterations per subset
    double convergence_px = 1e-4;   // stop when the update moves the subset corners less (px)
    double min_zncc = 0.7;          // points correlating worse are rejected
    int strain_window = 1;          // half-width, in grid points, of the plane fit for gradients
    double guess_u = 0, guess_v = 0; // px, initial guess around which the seed is searched
    int margin = 1;                 // px kept free between subsets and the image edge
    // Gaussian low-pass of both images before correlation (px, 0 = off). It damps the image
    // frequencies near Nyquist where the cubic spline's interpolation bias lives.
    // 0.8 px takes the bias on DIC Challenge sample 5 from 0.0036 to 0.0003 px (docs/imaging.md).
    double prefilter_sigma_px = 0.8;
    int step_y = 0;                 // px between rows of points; 0: same as step
};

// Paper sizes from the mean grain size in pixels (Table 2: d = 52 px -> 165 px, step 41).
inline int paper_subset_px(double d_px) {
    const int n = static_cast<int>(std::lround(std::sqrt(10.0) * d_px));
    return n % 2 ? n : (std::sqrt(10.0) * d_px >= n ? n + 1 : n - 1);
}
inline int paper_step_px(double d_px) {
    return static_cast<int>(std::lround(std::sqrt(10.0) * d_px / 4));
}
inline int paper_ball_radius_px(double d_px) {
    return static_cast<int>(std::lround(std::sqrt(10.0) * d_px / 2));
}

} // namespace mush::analysis

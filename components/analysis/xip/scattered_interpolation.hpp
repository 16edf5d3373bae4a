#pragma once
// Smooth field through scattered values: a thin-plate spline (with a little smoothing so noisy
// points do not make it oscillate), solved with Eigen, evaluated on a coarse lattice and
// interpolated bilinearly to every pixel (the fields it serves, sample thickness, are smooth).
#include "image/image.hpp"

#include <vector>

namespace mush::analysis {

struct ScatteredPoint {
    double x = 0, y = 0; // px
    double value = 0;
};

// Field of w x h px. With fewer than 3 points the mean (or `fallback` with none) everywhere.
Image interpolate_scattered(const std::vector<ScatteredPoint>& pts, int w, int h, double fallback,
                            double smoothing = 1e-3, int lattice_px = 16);

} // namespace mush::analysis

#pragma once
// Intensity normalisation as imaging beamlines do it: T = (I - D) / (O - D) with D the dark
// current and O the open beam (flat field), then division by the dose measured in a reference
// region (so frames with different beam current compare), and outlier (hot/dead pixel and
// gamma-spot) replacement by the 3x3 median.
#include "image/image.hpp"

#include <limits>

namespace mush::analysis {

struct Region {
    int x0 = 0, y0 = 0, width = 0, height = 0; // px; width 0 = none
    bool empty() const { return width <= 0 || height <= 0; }
};

struct NormalizationSettings {
    Region dose_region;               // reference region of constant transmission
    // Target mean transmission of the dose region; NaN: take this frame's own (no correction).
    double dose_reference = std::numeric_limits<double>::quiet_NaN();
    double outlier_threshold = 0;     // robust sigmas from the 3x3 median; 0 = off
};

struct NormalizationReport {
    size_t outliers = 0;      // pixels replaced by their median
    double dose_factor = 1;   // the transmission was divided by this
    double dose_region_mean = std::numeric_limits<double>::quiet_NaN(); // before correction
};

// Replaces pixels further than `threshold` robust standard deviations (1.4826 MAD of the
// residual to the 3x3 median) from their 3x3 median; returns the count.
size_t replace_outliers(Image& im, double threshold);

// Mean over a region (InputError if it is outside the image).
double region_mean(const Image& im, const Region& r);

Image normalize_intensity(const Image& raw, const Image& dark, const Image& open_beam,
                          const NormalizationSettings& s, NormalizationReport* report = nullptr);

} // namespace mush::analysis

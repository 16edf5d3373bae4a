#pragma once
// Neighbourhood filters used by normalisation, synthesis and XIP. All treat the image border by
// clamping the window to the image (means over the pixels that exist), never by zero padding.
#include "image/image.hpp"

#include <cstdint>
#include <vector>

namespace mush::analysis {

// Mean over a (2h+1) x (2h+1) window (summed-area table, O(1) per pixel).
Image box_mean(const Image& in, int half_width);
// Mean over the window of the pixels whose mask is non-zero; NaN where the window has none.
Image masked_box_mean(const Image& in, const std::vector<uint8_t>& valid, int half_width);
// Separable Gaussian blur with standard deviation sigma_px (kernel truncated at 4 sigma).
Image gaussian_blur(const Image& in, double sigma_px);
// Median of the 3x3 neighbourhood (border pixels use the pixels that exist).
Image median3x3(const Image& in);
// 3x3 mean, ImageJ's "smooth" (used before the rolling ball as ImageJ does by default).
Image mean3x3(const Image& in);

} // namespace mush::analysis

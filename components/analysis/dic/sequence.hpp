#pragma once
// DIC of an image sequence as the paper does it (DaVis "sum of differential"): each frame k is
// correlated with frame k-1 and the increments are summed along the material point, so the
// accumulated displacement of reference point X is U_k(X) = U_{k-1}(X) + dU_k(X + U_{k-1}(X)),
// the increment interpolated bilinearly at the point's current position. Strains are then
// computed from the accumulated field (polar decomposition, rotation removed).
#include "dic/dic_field.hpp"
#include "dic/settings.hpp"
#include "image/image.hpp"

#include <filesystem>
#include <nlohmann/json.hpp>
#include <vector>

namespace mush::analysis {

struct SequenceReport {
    size_t pairs = 0, points = 0;
    double mean_valid_fraction = 0, wall_s = 0;
};

// Accumulated fields, one per frame after the first (index k-1 for frame k).
std::vector<DicField> accumulate_sequence(const ImageStack& stack, const DicSettings& s,
                                          std::vector<double>* valid_fraction = nullptr);

// Runs accumulate_sequence and writes the run directory `out`: dic.h5 + dic.xmf (fields per
// frame, px and 1), dic_NNNN.csv per frame, summary.json, log.txt.
SequenceReport correlate_sequence(const ImageStack& stack, const DicSettings& s,
                                  const std::filesystem::path& out, const nlohmann::json& config);

// Bilinear interpolation of a grid field at (x, y) px; NaN if a contributing point is NaN or
// (x, y) is outside the grid.
double sample_grid(const DicField& f, const std::vector<double>& values, double x, double y);

} // namespace mush::analysis

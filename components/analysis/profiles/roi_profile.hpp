#pragma once
// ROI profiles of Figs. 7-10: a field averaged across a rectangular region of interest, either
// along y (red ROI across the parting plane: a profile over x) or along x (blue ROI ahead of the
// plate: a profile over y). Fields are images (XIP: eps_vol) or DIC grids (divergence
// exx + eyy, shear exy).
#include "dic/dic_field.hpp"
#include "image/image.hpp"
#include "normalize/normalize.hpp"

#include <vector>

namespace mush::analysis {

enum class AverageAlong { Y, X };

struct RoiProfile {
    std::vector<double> coordinate_px; // x (AverageAlong::Y) or y (AverageAlong::X)
    std::vector<double> mean;          // NaN where the ROI holds no finite value
    std::vector<int> count;
};

RoiProfile roi_profile(const Image& field, const Region& roi, AverageAlong along);
RoiProfile roi_profile(const DicField& f, const std::vector<double>& values, const Region& roi,
                       AverageAlong along);

// exx + eyy per DIC point (the in-plane volumetric strain, small-strain divergence of u).
std::vector<double> dic_divergence(const DicField& f);

} // namespace mush::analysis

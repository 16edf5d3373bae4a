#pragma once
// Rotation-free strains from a DIC displacement grid: the displacement gradient by a least-squares
// plane over (2w+1)^2 neighbouring points, F = I + grad u, the polar decomposition F = R U (Eigen's
// symmetric eigen-solver gives U = sqrt(F^T F)) and the Biot strain U - I.
#include "dic/dic_field.hpp"

#include <Eigen/Dense>

namespace mush::analysis {

// Fills exx, eyy, exy of `f` from its u, v. Points with fewer than 3 valid non-collinear
// neighbours get NaN.
void compute_strains(DicField& f, int window_half_width);

// Polar decomposition of a 2x2 deformation gradient: returns the right stretch U (F = R U).
Eigen::Matrix2d right_stretch(const Eigen::Matrix2d& F);

} // namespace mush::analysis

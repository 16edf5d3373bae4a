#pragma once
// Grains to pixels with anti-aliasing: pixels cut by a grain edge are sub-sampled
// (supersample^2 points), pixels well inside or outside take the exact value.
#include "image/image.hpp"
#include "synth/geometry.hpp"
#include "synth/grain_state.hpp"

#include <vector>

namespace mush::analysis {

// Fraction of each pixel covered by the union of the disks (the 2D solid fraction).
Image grain_coverage(const GrainState& g, const ImagingGeometry& geo);

// Solid path length (m) through spheres of the grains' radii centred in the mid-plane of a slab
// of thickness `slab_m`: chord 2 sqrt(r^2 - rho^2), clipped to the slab (pixel mean).
Image sphere_path_length(const GrainState& g, const ImagingGeometry& geo, double slab_m);

// Speckle rendering: each grain painted in its grey value (grey[k]), `background` elsewhere.
Image grain_speckle(const GrainState& g, const ImagingGeometry& geo, const std::vector<float>& grey,
                    float background);

} // namespace mush::analysis

#pragma once
// The paper's speckle rendering of simulations for DIC (section 3.2): every grain painted in a
// random grey level (fixed per grain index, so it follows the grain through a sequence), with
// the pixel size and field of view of the experiment.
#include "image/image.hpp"
#include "synth/geometry.hpp"
#include "synth/grain_state.hpp"

#include <cstdint>
#include <vector>

namespace mush::analysis {

struct SpeckleSettings {
    float grey_min = 60, grey_max = 250; // grain grey levels (8-bit scale)
    float background = 20;               // liquid
    uint64_t seed = 1;
};

// Grey level of grain k: a hash of (seed, k), uniform in [grey_min, grey_max].
std::vector<float> grain_grey_levels(size_t n, const SpeckleSettings& s);

Image render_speckle(const GrainState& g, const ImagingGeometry& geo, const SpeckleSettings& s);

} // namespace mush::analysis

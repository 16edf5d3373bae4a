#include "synth/speckle.hpp"

#include "synth/rasterize.hpp"

namespace mush::analysis {

std::vector<float> grain_grey_levels(size_t n, const SpeckleSettings& s) {
    std::vector<float> g(n);
    for (size_t k = 0; k < n; ++k) {
        // splitmix64 of (seed, k): independent of how many grains there are.
        uint64_t z = s.seed * 0x9E3779B97F4A7C15ull + (k + 1) * 0xBF58476D1CE4E5B9ull;
        z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
        z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
        z ^= z >> 31;
        const double u = double(z >> 11) / double(1ull << 53);
        g[k] = static_cast<float>(s.grey_min + u * (s.grey_max - s.grey_min));
    }
    return g;
}

Image render_speckle(const GrainState& g, const ImagingGeometry& geo, const SpeckleSettings& s) {
    return grain_speckle(g, geo, grain_grey_levels(g.size(), s), s.background);
}

} // namespace mush::analysis

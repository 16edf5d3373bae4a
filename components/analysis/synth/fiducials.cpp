#include "synth/fiducials.hpp"

#include "common/error.hpp"
#include "synth/grain_state.hpp"
#include "synth/rasterize.hpp"

#include <algorithm>
#include <cmath>

namespace mush::analysis {

void apply_fiducials(Image& intensity, const ImagingGeometry& geo, const ImagingGeometry& frame0,
                     const FiducialMarkers& m) {
    if (m.empty())
        return;
    if (m.x_m.size() != m.y_m.size() || !(m.radius_m > 0))
        throw InputError("fiducials: " + std::to_string(m.x_m.size()) + " x and " +
                         std::to_string(m.y_m.size()) + " y positions with radius " +
                         std::to_string(m.radius_m) +
                         " m: expected as many of each and a radius > 0");
    if (intensity.width != geo.width || intensity.height != geo.height) // the caller's mistake
        throw RuntimeFailure("fiducials: an image of " + std::to_string(intensity.width) + " x " +
                             std::to_string(intensity.height) + " px for a field of view of " +
                             std::to_string(geo.width) + " x " + std::to_string(geo.height));
    // The markers as disks in the scene (m), where frame 0's field of view put them.
    GrainState disks;
    for (size_t i = 0; i < m.x_m.size(); ++i) {
        disks.x.push_back(frame0.origin_x_m + m.x_m[i]);
        disks.y.push_back(frame0.origin_y_m + m.y_m[i]);
        disks.r.push_back(m.radius_m);
    }
    // Finer edges than the grains get: a marker's centroid is the registration, and coverage
    // in steps of 1/supersample^2 pins it towards the pixel grid.
    ImagingGeometry fine = geo;
    fine.supersample = std::max(geo.supersample, 16);
    const Image c = grain_coverage(disks, fine);
    const double absorbed = 1.0 - std::exp(-m.attenuation);
    for (size_t p = 0; p < intensity.size(); ++p)
        intensity.pixels[p] *= static_cast<float>(1.0 - c.pixels[p] * absorbed);
}

} // namespace mush::analysis

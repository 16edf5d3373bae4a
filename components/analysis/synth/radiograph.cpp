#include "synth/radiograph.hpp"

#include "common/error.hpp"
#include "synth/rasterize.hpp"

#include <algorithm>
#include <cmath>

namespace mush::analysis {

GrainShape parse_grain_shape(const std::string& s) {
    if (s == "column")
        return GrainShape::Column;
    if (s == "sphere")
        return GrainShape::Sphere;
    throw InputError("grain shape '" + s + "': expected 'column' or 'sphere'");
}

Image solid_path_length(const GrainState& g, const ImagingGeometry& geo, const SampleModel& s,
                        const Image* thickness) {
    Image ls;
    if (s.shape == GrainShape::Column) {
        ls = grain_coverage(g, geo);
        for (size_t i = 0; i < ls.size(); ++i)
            ls.pixels[i] *= static_cast<float>(thickness ? thickness->pixels[i] : s.thickness_m);
    } else {
        ls = sphere_path_length(g, geo, s.thickness_m);
        if (thickness)
            for (size_t i = 0; i < ls.size(); ++i)
                ls.pixels[i] = std::min(ls.pixels[i], thickness->pixels[i]);
    }
    for (int j = 0; j < std::min(s.window_only_rows, geo.height); ++j)
        std::fill(ls.row(j), ls.row(j) + geo.width, 0.0f);
    return ls;
}

Image transmitted_intensity(const Image& ls, const SampleModel& s, const Image* thickness) {
    Image out(ls.width, ls.height);
    const double cell = std::exp(-s.mu_cell_per_m * s.cell_thickness_m);
    for (int j = 0; j < ls.height; ++j)
        for (int i = 0; i < ls.width; ++i) {
            const size_t k = static_cast<size_t>(j) * ls.width + i;
            const double L = j < s.window_only_rows ? 0.0
                                                    : (thickness ? thickness->pixels[k]
                                                                 : s.thickness_m);
            const double lsk = ls.pixels[k];
            out.pixels[k] = static_cast<float>(s.incident_counts * cell *
                                               std::exp(-s.mu_liquid_per_m * (L - lsk) -
                                                        s.mu_solid_per_m * lsk));
        }
    return out;
}

} // namespace mush::analysis

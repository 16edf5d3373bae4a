#pragma once
// The forward model of Eq. 1: I_SL = I_0 exp(-mu_cell L_cell) exp(-mu_L (L_alloy - L_S))
// exp(-mu_S L_S), per pixel, from a grain state.
//
// What a 2D grain stands for in 3D (GrainShape):
//  - Column (default): a cylinder through the whole sample thickness. The thin-sample experiments
//    are about one grain thick and the 2D DEM's packing fraction is then the volumetric solid
//    fraction, so L_S / L_alloy is the pixel's area coverage; this is what XIP assumes.
//  - Sphere: a sphere of the grain's radius centred in the sample mid-plane, its chord clipped by
//    the windows; L_S / L_alloy < 1 even at grain centres when 2r < L_alloy.
#include "image/image.hpp"
#include "synth/geometry.hpp"
#include "synth/grain_state.hpp"

#include <string>

namespace mush::analysis {

enum class GrainShape { Column, Sphere };
GrainShape parse_grain_shape(const std::string& s); // "column" | "sphere"

struct SampleModel {
    double thickness_m = 180e-6;      // L_alloy^0 (paper: 180 +- 30 um)
    double mu_liquid_per_m = 4910;    // Table 1, 66% solid: 49.1 cm^-1
    double mu_solid_per_m = 2130;     // Table 1, 66% solid: 21.3 cm^-1
    double mu_cell_per_m = 2400;      // Al2O3 windows at 16 keV (assumed, ~24 cm^-1)
    double cell_thickness_m = 300e-6; // both windows together (assumed)
    double incident_counts = 30000;   // I_0 per pixel per exposure (16-bit detector)
    GrainShape shape = GrainShape::Column;
    // Rows at the top of the field of view that see only the windows (no alloy): the reference
    // region for dose normalisation, as above a sample on a beamline.
    int window_only_rows = 0;
};

// Solid path length L_S (m) per pixel. `thickness` (m per pixel) overrides the uniform sample
// thickness when given (LBM or a deformed sample); L_S never exceeds it.
Image solid_path_length(const GrainState& g, const ImagingGeometry& geo, const SampleModel& s,
                        const Image* thickness = nullptr);

// Noise-free transmitted intensity (counts) per Eq. 1.
Image transmitted_intensity(const Image& solid_path_m, const SampleModel& s,
                            const Image* thickness = nullptr);

} // namespace mush::analysis

#pragma once
// Fiducial markers: small opaque dots (tungsten particles, holes in a gold foil) fixed to a cell
// window beside the sample, as beamline users put them to register radiographs. They move with
// the cell and the sample when the stage or furnace drifts and nothing else moves them, so the
// shift of their image from frame to frame is the drift (experiment/drift_registration.hpp).
#include "image/image.hpp"
#include "synth/geometry.hpp"

#include <vector>

namespace mush::analysis {

struct FiducialMarkers {
    // Centres in the field of view of frame 0 (m): x from its left edge, y up from its bottom
    // edge, as an experiment's declaration gives them.
    std::vector<double> x_m, y_m;
    double radius_m = 0;
    // mu t of one marker (dimensionless): 4 transmits exp(-4) = 1.8%, about 20 um of tungsten
    // at 16 keV.
    double attenuation = 4;
    bool empty() const { return x_m.empty(); }
};

// Multiplies `intensity`, rendered with geometry `geo` (frame k, drifted or not), by the
// markers' transmission: a pixel a marker covers by the fraction c transmits
// 1 - c (1 - exp(-attenuation)), linear in c, so a marker that moves inside a region leaves the
// region's mean intensity as it was. `frame0` is the undrifted geometry the centres are given in.
void apply_fiducials(Image& intensity, const ImagingGeometry& geo, const ImagingGeometry& frame0,
                     const FiducialMarkers& m);

} // namespace mush::analysis

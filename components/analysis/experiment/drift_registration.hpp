#pragma once
// Registration of a radiograph sequence on fiducial markers (synth/fiducials.hpp): each marker
// is found in every frame by the centroid of its absorption, 1 - T / T_background, in a window
// around where it was last, and the frames are resampled so that the markers stand where they
// stood in frame 0. A drifting stage then moves nothing the XIP and DIC of the sequence see.
//
// A centroid, not a DIC subset: a round marker is unchanged by a rotation about its centre, which
// leaves the affine subset's Gauss-Newton system singular. The markers must sit on a clean
// background (the window-only rows at the top of the field of view): a grain moving beside one
// would pull its centroid.
#include "image/image.hpp"

#include <vector>

namespace mush::analysis {

struct MarkerDrift {
    // Per frame (frame 0 first, 0 there): the markers' mean shift from frame 0 in px, x to the
    // right and y down the image (rows), and the largest distance of one marker's shift from
    // that mean (px): the markers' disagreement, which a rigid drift keeps near 0.
    std::vector<double> dx_px, dy_px, spread_px;
};

// Tracks markers of radius `radius_px` whose frame-0 centres are near (x_px[i], y_px[i]) (image
// px, pixel centres at integers) in the top `clean_rows` rows (0: the whole image), where
// nothing else absorbs; each window is cut 3 px short of them (the blur of what lies below). Frames are transmissions (normalised).
// InputError when a marker comes within its radius + 2 px of the clean rows' or the image's
// edge, or cannot be found (no absorption in its window).
MarkerDrift track_markers(const ImageStack& frames, const std::vector<double>& x_px,
                          const std::vector<double>& y_px, double radius_px, int clean_rows = 0);

// `im` resampled at (x + dx, y + dy) (cubic B-spline; positions outside taken at the nearest
// edge): the image shifted back by (dx, dy) px.
Image shifted_back(const Image& im, double dx, double dy);

} // namespace mush::analysis

#pragma once
// A step-wedge experiment as its experiment.ini declares it ([experiment] kind = stepwedge,
// [stepwedge] thicknesses and image files per data set), its images read and normalised:
// dark current subtracted, gamma spots replaced, every image's dose measured in the open-beam
// region (pixels with no wedge and no black body, found from the data) relative to the open beam.
#include "common/options.hpp"
#include "image/image.hpp"

#include <filesystem>
#include <string>
#include <vector>

namespace mush::diagnose::imaging {

// Declares the [stepwedge] keys (experiment geometry and files) and the [imaging] keys (how the
// images are analysed) on `opts`.
void declare_stepwedge_options(Options& opts);

struct StepWedgeSet {
    std::string name; // "20s"
    // Dark-subtracted, spot-cleaned images divided by their dose (so all are on the open beam's
    // scale): `sample` = filled wedges, `empty` = empty wedges, bb_* the same with the dot grid.
    analysis::Image open_beam, empty, sample, bb_empty, bb_sample;
    double dose_empty = 1, dose_sample = 1, dose_bb_empty = 1, dose_bb_sample = 1;
    // The open beam with the dot grid (`stepwedge.bb_open_beam`, optional; empty if not given):
    // the background with no wedge in the beam, the instrument's own. Not in the model (its
    // reference is the empty wedges, so the open beam's background cancels in the doses); it
    // is measured and reported beside the empty and filled scenes' backgrounds.
    analysis::Image bb_open_beam;
    double dose_bb_open_beam = 1;
    size_t spots_replaced = 0;
    double open_level = 0; // mean dark-subtracted open-beam counts in the open region
};

struct StepWedgeExperiment {
    std::filesystem::path data_dir;  // where its images are
    std::vector<double> thickness_m; // declared, in increasing order
    double pixel_size_m = 0;
    std::vector<uint8_t> bb_mask;     // non-zero on the black-body dots
    std::vector<uint8_t> open_region; // open beam: no wedge, no dot, no structure
    std::vector<StepWedgeSet> sets;
    int width = 0, height = 0;
};

// `data_root`: the shared data folder that [experiment] data is relative to.
StepWedgeExperiment load_stepwedge(const Options& opts, const std::filesystem::path& data_root);

// Median of the values of `im` where `mask` is non-zero (InputError naming `what` if none).
double masked_median(const analysis::Image& im, const std::vector<uint8_t>& mask,
                     const std::string& what);

} // namespace mush::diagnose::imaging

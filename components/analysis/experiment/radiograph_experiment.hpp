#pragma once
// A grain-liquid radiography experiment as the paper measures it (sections 2.2-2.3): a stack of
// raw radiographs of a thin semi-solid sample pushed by a plate, with a dark and an open-beam
// frame. analyse_experiment() normalises the frames (dark, open beam, dose from the window-only
// rows at the top), runs XIP (Eqs. 2-9: solid fraction and volumetric strain fields) and DIC of
// the sequence (summed frame-to-frame increments), and reduces the last frame's fields to the
// profiles the measured-data loop compares (binned along lines; every value normalised by the
// push-plate displacement u_p, or dimensionless):
//   delta_ahead   Eq. 11's delta(Y)/u_p along the plate's middle line, Y from 1 d ahead
//   uy_near       vertical grain displacement / u_p across x, band from the plate to H/3 above it
//   uy_far        the same in the band from 2H/3 to the top of the field of view
//   ux_mid        horizontal grain displacement / u_p across x, band from the plate to the top
//   eps_vol       XIP volumetric strain along y above the plate (ROI = the plate's width)
// H is the height of the field of view above the plate. Sizes follow the paper from the declared
// mean grain size d: DIC subset nearest odd of sqrt(10) d, step sqrt(10) d / 4, REV sqrt(10) d.
#include "common/options.hpp"
#include "dic/dic_field.hpp"
#include "image/image.hpp"
#include "profiles/displacement_profile.hpp"
#include "synth/fiducials.hpp"

#include <string>
#include <vector>

namespace mush::analysis {

// What a real experiment declares (experiment.ini), SI units. Positions are in the field of
// view: x from its left edge, y up from its bottom edge.
struct ExperimentDeclaration {
    std::string alloy;
    double pixel_size_m = 10e-6;
    int window_only_rows = 0;         // top rows that see the windows only (dose reference)
    double frame_interval_s = 1;      // time between frames
    double mu_liquid_per_m = 4910, mu_solid_per_m = 2130;
    double mean_grain_size_m = 130e-6, solid_fraction = 0.66;
    double sample_width_m = 0, sample_height_m = 0, sample_thickness_m = 180e-6;
    double plate_x_min_m = 0, plate_x_max_m = 0; // push plate's extent in x
    double plate_y_m = 0;                        // its top face at frame 0
    double plate_speed_m_per_s = 30e-6;
    // Markers on the cell window, inside the window-only rows ([fiducials] x, y, radius): when
    // there are any, the frames are registered on them (experiment/drift_registration.hpp).
    FiducialMarkers fiducials;
};

// The keys of experiment.ini: [experiment] alloy, frame_interval, window_only_rows, stack, dark,
// open_beam; [sample] width, height, thickness, mean_grain_size, solid_fraction, mu_liquid,
// mu_solid; [plate] x_min, x_max, y, speed; [fiducials] x, y, radius. With `common`, also
// [experiment] kind, description, pixel_size and data (the keys `mush diagnose` declares for every
// kind of experiment).
void declare_experiment_options(Options& o, bool common);
ExperimentDeclaration experiment_declaration(const Options& o);

// Observables of one analysed experiment (or model run), in a fixed order.
struct ProfileSet {
    std::vector<std::string> labels, group;
    // What each value is ("displacement / u_p", "volumetric strain"): profiles of one quantity
    // can share a noise estimate, profiles of unlike ones cannot.
    std::vector<std::string> quantity;
    std::vector<double> coordinate_m, value;
    size_t size() const { return value.size(); }
};

struct ExperimentAnalysis {
    std::vector<DicField> dic;      // accumulated DIC field of frames 1..n (px)
    std::vector<Image> eps_vol;     // XIP volumetric strain of frames 1..n
    std::vector<double> plate_displacement_m; // u_p of frames 0..n
    DisplacementProfile delta_last; // Eq. 11 scan of the last frame (1 um steps)
    ProfileSet profiles;
    double g_S0 = 0, L_alloy0_m = 0; // XIP of frame 0 (Eqs. 2b, 4a)
    double dic_valid_fraction = 0;   // last frame
    // The sample's drift that the fiducials measured, per frame (frame 0 first; empty without
    // markers): x to the right, y up (m), and the markers' largest disagreement (m).
    std::vector<double> drift_x_m, drift_y_m, drift_spread_m;
    int subset_px = 0, step_px = 0, rev_px = 0;
    double wall_s = 0;
};

// `raw` frames 0..n (counts), `dark` and `open_beam` (counts). `bins` profile points per line.
// InputError when the stack has fewer than two frames, sizes differ, the plate is outside
// the field of view or a declared marker is not inside the window-only rows.
ExperimentAnalysis analyse_experiment(const ImageStack& raw, const Image& dark,
                                      const Image& open_beam, const ExperimentDeclaration& d,
                                      int bins = 8);

} // namespace mush::analysis

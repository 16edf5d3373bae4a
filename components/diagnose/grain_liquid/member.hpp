#pragma once
// One ensemble member of the grain-liquid model: a coupled run (`mush run` of the setup's
// workflow with the member's seed and the effects' options as overrides), its radiographs
// rendered with the detector, and the same imaging pipeline as for the experiment
// (analysis::analyse_experiment: XIP, DIC, profiles). Runs and their observables are cached by
// fingerprint under Setup::cache, so a configuration seen before costs nothing; members run
// concurrently as child processes, Setup::jobs at a time.
#include "common/run_directory.hpp"
#include "experiment/radiograph_experiment.hpp"
#include "grain_liquid/setup.hpp"

#include <filesystem>
#include <string>
#include <vector>

namespace mush::diagnose::grain_liquid {

// The values every candidate effect and the base parameter set in one run (off: 0 / false).
struct Knobs {
    double friction = 0.05;        // dem.friction (base parameter)
    double gravity = 0;            // m/s^2 along -y, with buoyancy (dem.gravity, liquid_density)
    bool side_wall = false;        // generate.keep_left_wall
    double hele_shaw_gap = 0;      // m, lbm.hele_shaw_gap (0: off)
    double window_friction = 0;    // Pa s/m, dem.window_friction
    double plate_tilt = 0;         // rad, shear.plate_tilt (positive: right end higher)
    double drift_x = 0, drift_y = 0; // m per frame, sample drift (imaging)
    double dose_decay = 0;         // relative dose change per frame (imaging)
    double magnification_drift = 0; // relative change of the magnification per frame (imaging)
    // Further `mush run` overrides, space-separated (synth-experiment: an effect outside the
    // candidate library).
    std::string extra_overrides;
    bool operator==(const Knobs&) const = default;
};

// The field of view and frames every member is rendered with (the experiment's).
struct Frames {
    analysis::ExperimentDeclaration decl;
    int width_px = 0, height_px = 0;
    int frames = 0; // including frame 0
};

struct MemberResult {
    analysis::ProfileSet profiles;
    std::vector<double> delta_relative; // Eq. 11 scan delta/u_p of the last frame
    double run_wall_s = 0, imaging_wall_s = 0;
    bool run_reused = false;
};

// The `mush run` overrides of a member (seed, frames, plate speed, effects).
std::vector<std::string> run_overrides(const Setup& s, const Frames& f, const Knobs& k, long seed);

// Runs (or finds in the cache) the coupled run of every job and returns its run directory.
struct Job {
    Knobs knobs;
    long seed = 0;
    uint64_t noise_seed = 1; // detector noise of the rendering
};
std::vector<MemberResult> run_members(const Setup& s, const Frames& f,
                                      const std::vector<Job>& jobs, Log* log);

// Radiographs of a finished run: frame 0 from generate/sample.h5, frame k from the shear
// snapshot after k frame intervals; the field of view placed on the run's push plate where the
// declaration puts it. Also the run's plate geometry (m, in the run's coordinates).
struct Rendered {
    analysis::ImageStack raw;
    analysis::Image dark, open_beam;
    double plate_x_min = 0, plate_x_max = 0, plate_y0 = 0; // m, run coordinates
    double origin_x = 0, origin_y = 0;                     // m, field of view's lower-left
};
// The field of view is placed on the run's plate where the declaration puts it.
Rendered render_run(const Setup& s, const Frames& f, const std::filesystem::path& run_dir,
                    const Knobs& k, uint64_t noise_seed);

// The push plate of a finished run (m, the run's coordinates; y0 its top face at frame 0).
struct PlateGeometry {
    double x_min = 0, x_max = 0, y0 = 0;
};
PlateGeometry run_plate(const Setup& s, const Frames& f, const std::filesystem::path& run_dir);

// The generated sample's extent (m): the bounding box of its grains before the plate moves.
struct SampleExtent {
    double x_min = 0, x_max = 0, y_min = 0, y_max = 0;
    double width() const { return x_max - x_min; }
    double height() const { return y_max - y_min; }
};
SampleExtent sample_extent(const std::filesystem::path& run_dir);

// The generate stage alone of the member workflow for one seed (a second or two): its
// generate/sample.h5 says the member's sample size before any ensemble runs.
std::filesystem::path generated_sample(const Setup& s, long seed);

// Runs one `mush run` (or reuses it) and returns its directory.
std::filesystem::path coupled_run(const Setup& s, const Frames& f, const Knobs& k, long seed,
                                  bool* reused = nullptr);

} // namespace mush::diagnose::grain_liquid

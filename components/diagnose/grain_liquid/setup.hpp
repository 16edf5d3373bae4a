#pragma once
// Settings of the grain-liquid model (`[experiment] kind = grain_liquid`): the coupled run every
// ensemble member makes (a `mush run` workflow), the ensemble, how its radiographs are rendered
// (the same detector as the experiment's, so that both go through one imaging pipeline), and
// the physical values the effects need (liquid density and viscosity, cell thickness).
#include "common/options.hpp"
#include "experiment/radiograph_experiment.hpp"
#include "synth/detector.hpp"
#include "synth/radiograph.hpp"

#include <filesystem>
#include <string>
#include <vector>

namespace mush::diagnose::grain_liquid {

struct Setup {
    std::filesystem::path workflow; // base `mush run` workflow (stages generate, shear)
    std::string workflow_text;
    std::vector<long> seeds;        // ensemble: one generated assembly per seed
    // Assemblies run at the base configuration only, for the noise floor (with `seeds`): the
    // floor is the spread of every assembly, the prediction and the signatures the mean over
    // `seeds` alone (docs/diagnose.md, "How many assemblies the noise floor needs").
    std::vector<long> noise_seeds;
    int jobs = 2;                   // members run at once (child processes)
    std::filesystem::path cache;    // run cache (by fingerprint)
    std::filesystem::path bin_dir;  // where `mush` is
    int bins = 8;                   // points per profile
    std::vector<std::string> candidates;
    double friction_start = 0.05, friction_step = 0.05;
    double min_film_thickness = 1e-6; // m: bounds window_friction (c <= 2 mu / h_f)
    // Physical values from the workflow (its [lbm] and [dem] sections).
    double liquid_density = 2787, viscosity = 1.7e-3, cell_thickness = 180e-6,
           dem_thickness = 1.0;
    double coupling_dt = 6.66e-4;
    int n_sub = 10;
    // Rendering of a member's radiographs.
    analysis::SampleModel sample;
    analysis::DetectorModel detector;
    int supersample = 2;
};

// [grain_liquid] and [render] keys (the experiment's own keys are declared separately).
void declare_setup_options(Options& o);
Setup make_setup(const Options& o);

// Where `mush` lives: grain_liquid.bin_dir, else $MUSH_BIN_DIR, else the build's bin folder.
std::filesystem::path default_bin_dir();

} // namespace mush::diagnose::grain_liquid

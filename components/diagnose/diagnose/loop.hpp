#pragma once
// The measured-data loop, the same for every model:
//   1. fit the base model's free parameters;
//   2. residual against the noise floor;
//   3. attribution of the residual to the candidate effects (attribution.hpp);
//   4. switch on the best significant candidate, refit everything, and repeat from 2 while a
//      candidate is significant (the refit must itself lower chi2 significantly, same test)
//      and the residual is not consistent with the noise floor (chi-square test of the fit);
//   5. verdict (below); report.hpp writes it out.
// Verdicts:
//   "explained"        the error after (with the effects added, if any) is within
//                      `explained_factor` of the noise floor (per observable the smaller of
//                      the base's and the final configuration's, Model::noise_at) and its
//                      chi2 there is consistent with the noise (a chi-square variable of its
//                      degrees of freedom exceeds its chi2_calibrated, which allows for a
//                      noise floor that is itself estimated, with probability >=
//                      `explained_p`); with nothing added (the base model is at
//                      the floor and no candidate is significant) `base_model_sufficient`;
//   "no known effect explains the residual"  otherwise: no candidate is significant while the
//                      residual is above the floor, or the added ones leave it above the floor
//                      (then `partly_explained` is true: what was added is real, the rest is
//                      not explained by any candidate).
#include "common/run_directory.hpp"
#include "diagnose/attribution.hpp"
#include "diagnose/residual.hpp"

#include <string>
#include <vector>

namespace mush::diagnose {

inline constexpr const char* verdict_explained = "explained";
inline constexpr const char* verdict_unexplained = "no known effect explains the residual";

struct LoopSettings {
    AttributionSettings attribution;
    int max_effects = 4;           // at most this many effects are switched on
    double explained_factor = 1.5; // error <= this x noise floor counts as explained
    // ... and the chi2 left must be one that noise reaches with probability >= explained_p: with
    // ~40 observables an RMS error of 1.5 x the floor is a chi2/dof of 2.25, which noise alone
    // gives with p ~ 1e-5. A grain-size gradient (outside the library) was put down to a side
    // wall that explained 0.40 of chi2 and left 70.3 for 41 dof (p = 0.003) at 1.28 x the floor.
    double explained_p = 0.01;
    // A residual that the verdict's own test calls noise (error within explained_factor of the
    // floor, a chi-square variable of its degrees of freedom exceeding its chi2 with probability
    // >= explained_p) gets nothing added, however a candidate scores. (The chi2 with the noise
    // as exact, the strict reading; the verdict's is chi2_calibrated.)
    bool stop_at_noise = true;
};

struct LoopStep {
    std::vector<Attribution> candidates; // ranked, on the residual before this step's addition
    int added = -1;                      // candidate switched on in this step (-1: none)
    std::string added_name;
    double refit_delta_chi2 = 0, refit_p_value = 1; // of the nonlinear refit with the effect on
    FitResult fit;                                  // after the addition
    ResidualSummary residual;
};

struct Diagnosis {
    FitResult base_fit;
    ResidualSummary base;
    std::vector<LoopStep> steps; // the last step adds nothing (why the loop stopped)
    FitResult final_fit;
    // The final fit against, per observable, the smaller of the base noise and the noise at its
    // own configuration (Model::noise_at): the error in the same metric (scale) as before, the
    // noise floor, chi2 and its p at that noise. The verdict is judged on it;
    // final_at_base_noise is the same fit against the base noise.
    ResidualSummary final;
    ResidualSummary final_at_base_noise;
    double final_p_noise = 1; // P(chi-square of final.dof > final.chi2_calibrated)
    std::vector<int> added;
    std::string verdict;
    bool partly_explained = false;
    bool base_model_sufficient = false; // "explained" with nothing added
    // false when the refit against the noise at the fitted configuration still moved on its
    // last pass and the noise there was not the one that pass was weighted by (the fit and
    // its noise did not agree: it may alternate between two configurations), or when the
    // third pass still moved (its noise is not asked for); the final fit is the last pass's
    bool noise_refit_settled = true;
    std::string stop_reason;
};

Diagnosis run_loop(const Model& model, const LoopSettings& settings, Log* log = nullptr);

} // namespace mush::diagnose

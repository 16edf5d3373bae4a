#pragma once
// Attribution: which candidate effect explains the residual. Each candidate's signature is how
// the observables move when its parameters leave their off values (forward differences of model
// runs, dm/dp). The noise-weighted residual is fitted (linear least squares, gsl_multifit_linear)
// onto the signatures of one candidate, or of a small combination, together with the Jacobian
// of the parameters already free (so that a signature the base model can absorb explains
// nothing). The explained fraction is the drop of chi2 over the current chi2.
//
// Tests. (1) Against the noise floor: with the noise floor as the measurement's standard
// deviation, a candidate that is absent lowers chi2 by a chi-square variable with as many degrees
// of freedom k as it has parameters; p_noise = gsl_cdf_chisq_Q(delta chi2, k). (2) Against what
// is left: when the model misses structure that no candidate has, any flexible term picks up a
// share of it and beats the noise floor; the F test F = (delta chi2 / k) / (chi2 after / dof
// after), p_lack_of_fit = gsl_cdf_fdist_Q(F, k, dof), asks that the candidate's improvement stand
// out against the remaining residual too. A candidate is significant when both p-values are
// below alpha and it explains at least min_explained_fraction of chi2. Where the noise floor is
// itself estimated (Observables::noise_dof: an ensemble of a few members) both statistics'
// distributions are drawn from that estimate's own uncertainty (drop_test.hpp).
#include "diagnose/drop_test.hpp"
#include "diagnose/fit.hpp"

#include <string>
#include <vector>

namespace mush::diagnose {

struct AttributionSettings {
    double alpha = 1e-3;                  // significance level of the chi2-drop test
    double min_explained_fraction = 0.05; // below this a candidate is not worth adding
    int max_combination = 2;              // candidates fitted together: 1 = alone only
    // true: each candidate (and combination) is scored by a full nonlinear refit of all free
    // parameters with it switched on, started from the linearised amplitudes (model runs; right
    // when an effect is large, where the signature at its off value is a poor guide). false: the
    // linear projection only (for models whose runs are expensive, e.g. coupled ensembles).
    bool refit = true;
    // Draws of pure noise from which the tests take their distributions where the noise floor
    // is itself estimated (drop_test.hpp); p-values resolve 1 / (1 + null_draws).
    int null_draws = 20000;
};

struct Attribution {
    std::vector<int> effects;      // candidate indices (one, or a combination)
    std::string name;              // "scattered_background" or "a + b"
    int parameters = 0;            // parameters the candidate(s) add
    double explained_fraction = 0; // (chi2 - chi2 with the candidate) / chi2
    double delta_chi2 = 0;
    double p_value = 1;       // p_noise: of delta_chi2 under "the candidate is absent"
    double p_lack_of_fit = 1; // F test against the residual left with it on
    bool significant = false;
    std::vector<double> amplitudes; // parameter values: refit, or off value + linear shift
    bool refitted = false;
    FitResult fit; // the refit with the candidate on (when refitted)
    // The noise-weighted columns its tests were made at: the free parameters', then its own
    // (drop_test.hpp), so that a later refit's drop is tested at the same design.
    Eigen::MatrixXd design;
};

// Every single candidate not in `active`, then (max_combination >= 2) every pair, ..., each
// ranked list sorted by explained fraction (largest first). Singles come first in the result.
// `tests`: the measurement's drawn tests when the caller holds them (the loop does, for every
// step; the draws depend on the measurement alone); null: made here from s.null_draws.
std::vector<Attribution> attribute(const Model& model, const FitResult& current,
                                   const std::vector<int>& active, const AttributionSettings& s,
                                   const DropTests* tests = nullptr);

} // namespace mush::diagnose

#pragma once
// Weighted nonlinear least squares of a model's free parameters (the base parameters plus those
// of the effects switched on) with GSL's trust-region Levenberg-Marquardt
// (gsl_multifit_nlinear). The Jacobian comes from forward differences of model runs, computed
// through Model::predict_many so that an ensemble model runs the perturbed configurations at once.
#include "diagnose/model.hpp"

#include <Eigen/Dense>
#include <string>
#include <vector>

namespace mush::diagnose {

struct FitResult {
    Configuration config;           // best fit (effects not active keep their off values)
    std::vector<double> prediction; // model at the best fit
    std::vector<std::string> names; // free parameters: "base.mu_20s", "dose_drift.log_gain_20s"
    std::vector<std::string> units;
    std::vector<double> values;      // best-fit values of the free parameters
    std::vector<double> uncertainty; // one standard deviation (see fit.cpp for the scaling)
    // per free parameter: empty, or why it sits at a bound of its physical range (then its
    // uncertainty is that of the fit held there, not a confidence interval)
    std::vector<std::string> bound;
    double chi2 = 0;
    int dof = 0;
    int iterations = 0;
    bool converged = false;
    Eigen::MatrixXd weighted_jacobian; // d((model) / noise) / d(parameter), n x free, at the fit
};

// The free parameters: all base parameters, then every parameter of each effect in `active`
// (indices into candidate_effects()). Starts from `start`. Weighted by the model's measured()
// noise, or by `against` (the same measurement with another noise: Model::noise_at).
FitResult fit_model(const Model& model, const Configuration& start, const std::vector<int>& active,
                    const Observables* against = nullptr);

// d(model_i)/d(p) by forward differences for the listed (effect, parameter) pairs at `at`
// (effect -1 = base parameter). One predict_many call; returns n x pairs.size().
Eigen::MatrixXd model_jacobian(const Model& model, const Configuration& at,
                               const std::vector<std::pair<int, int>>& parameters,
                               const std::vector<double>& prediction_at);

} // namespace mush::diagnose

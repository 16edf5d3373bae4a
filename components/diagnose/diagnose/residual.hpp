#pragma once
// Residual of a model against the measurement and the noise floor it is judged against. The
// error metric is the RMS of (measured - model) / scale, the noise floor the RMS of noise / scale
// (the same metric applied to one standard deviation of the measurement), and chi2 the sum of
// ((measured - model) / noise)^2 that the fits minimise and the significance tests use.
#include "diagnose/model.hpp"

#include <vector>

namespace mush::diagnose {

struct ResidualSummary {
    std::vector<double> residual; // measured - model, per observable
    double error = 0;             // RMS of residual / scale
    double noise_floor = 0;       // RMS of noise / scale
    double chi2 = 0;              // sum of (residual / noise)^2
    int dof = 0;                  // observables - free parameters
    // chi2 with the uncertainty of estimated noise taken out: per noise pool (Observables::
    // noise_pool) its sum of squares is an F variable (chi2 of its rows over a chi2 of its
    // noise's dof), mapped to the chi-square value of the same tail probability; the pools'
    // values add to a chi-square variable of all rows. Equal to chi2 where the noise is known.
    double chi2_calibrated = 0;
    double p_noise = 1; // P(chi-square of dof > chi2_calibrated): the residual is noise
    double reduced_chi2() const { return dof > 0 ? chi2 / dof : chi2; }
};

ResidualSummary summarize_residual(const Observables& measured, const std::vector<double>& model,
                                   int free_parameters);

// chi2_calibrated of a weighted residual (measured - model) / noise against m's noise pools.
double calibrated_chi2(const Observables& m, const std::vector<double>& weighted);

// Whether any of m's observables has a noise estimated from finitely many degrees of freedom
// (then chi2_calibrated differs from chi2).
bool noise_is_estimated(const Observables& m);

// (measured - model) / noise: the vector the least-squares fits see.
std::vector<double> weighted_residual(const Observables& measured,
                                      const std::vector<double>& model);

} // namespace mush::diagnose

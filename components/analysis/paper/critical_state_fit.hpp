#pragma once
// Least-squares fits of the critical state (GSL): the stress ratio M of q = M p' (a line through
// the origin, Fig. 13e-f) and the critical state line e = Gamma - lambda ln p' (Fig. 13i-j).
#include <vector>

namespace mush::analysis::paper {

struct ThroughOriginFit {
    double slope = 0;    // M
    double slope_sd = 0; // standard error of M
    double r2 = 0;       // 1 - SS_res / SS_tot about the mean of q
    // Standard deviation of q/p' over its mean (points with p' > 0): how constant the ratio is.
    // In a steady state q hardly varies, SS_tot is small and r2 is low even when q/p' is
    // constant; ratio_cv is the measure of "a constant q/p'".
    double ratio_cv = 0;
    int points = 0;
};
// q = M p'; InputError with fewer than 2 points or all p' = 0.
ThroughOriginFit fit_stress_ratio(const std::vector<double>& p, const std::vector<double>& q);

struct LogLinearFit {
    double gamma = 0;  // e at p' = 1 (in the unit of p', N/m)
    double lambda = 0; // -de/d ln p'
    double gamma_sd = 0, lambda_sd = 0;
    double r2 = 0;
    int points = 0;
};
// e = Gamma - lambda ln p'; needs >= 2 points with p' > 0 (others are skipped).
LogLinearFit fit_critical_state_line(const std::vector<double>& p, const std::vector<double>& e);

} // namespace mush::analysis::paper

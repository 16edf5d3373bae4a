#pragma once
// The two tests of a chi2 drop: switching a candidate on (k parameters) lowered chi2 by delta and
// left chi2_after with dof_after degrees of freedom.
//   against the noise floor: under "the candidate is absent" delta is chi-square with k degrees
//     of freedom, p_noise = P(chi2_k >= delta);
//   against what is left: F = (delta / k) / (chi2_after / dof_after) is F(k, dof_after),
//     p_lack_of_fit = P(F(k, dof_after) >= F).
// Both distributions hold when the noise floor is the measurement's exact sigma. A floor that
// is itself estimated (Observables::noise_dof: the spread of an ensemble of 3 members, 2
// degrees of freedom per row) is not: the weighted residual of pure noise is, per pool, a
// normal vector over the square root of that pool's chi2_nu / nu, and a candidate that loads
// on a pool whose spread came out small picks up a large share of chi2. Then the two
// distributions are drawn: per draw a residual that is, per pool, a standard normal vector
// (less its mean, to unit variance per row, where the pool is centred: Observables::
// noise_centred) over sqrt(u) with u ~ chi2_nu / nu (pure noise weighted by an estimate of nu
// degrees of freedom), fitted on the observed design's free columns alone and with the
// candidate's; a p-value is the share of draws at or beyond the observed statistic, (1 +
// count) / (1 + draws). With the noise known the draws would give the chi-square and F laws.
// The design is taken as the true one (its columns carry the same estimate's draw); measured
// level in docs/diagnose.md, "Session 26".
// Where the observables declare their noise's covariance (Observables::noise_covariance: a
// profile's neighbouring points and one assembly's profiles move together), the draws are of
// correlated noise: per draw, for the floor's estimate, per pool the mean square of noise_dof /
// rows (less one where centred) vectors L z (L L^T = the covariance), all pools from the same
// vectors (the same assemblies); for the residual one more such vector, less the share that
// lies along the floor's first vector where the prediction averages some of the floor's own
// assemblies (Observables::noise_residual_share) (docs/diagnose.md, "How many assemblies the
// noise floor needs").
#include "diagnose/model.hpp"

#include <Eigen/Dense>
#include <gsl/gsl_rng.h>
#include <vector>

namespace mush::diagnose {

struct DropTest {
    double p_noise = 1;       // against the noise floor
    double p_lack_of_fit = 1; // against the residual left
};

class DropTests {
  public:
    // The draws are made once, from a fixed seed (deterministic); none when the noise is known.
    explicit DropTests(const Observables& m, int draws = 20000);
    bool drawn() const { return draws_ > 0; }
    int draws() const { return draws_; }

    // `design`: the noise-weighted columns of the fit with the candidate on, the free
    // parameters' first and the candidate's k last (n x (free + k)).
    DropTest operator()(const Eigen::MatrixXd& design, int k, double delta,
                        double chi2_after) const;
    // P(noise leaves a chi2 >= chi2 after a fit on `free_design`'s columns), from the draws
    // (the verdict's test where the noise is estimated). Only where drawn().
    double p_residual(const Eigen::MatrixXd& free_design, double chi2) const;

  private:
    void draw_correlated(const Observables& m, const std::vector<int>& pool,
                         const std::vector<int>& rows, const std::vector<bool>& centred,
                         const std::vector<double>& nu, gsl_rng* rng);
    int draws_ = 0;
    Eigen::MatrixXd w_;       // n x draws: pure noise, weighted as the estimate weights it
    Eigen::VectorXd w_norm2_; // per draw its squared norm
};

} // namespace mush::diagnose

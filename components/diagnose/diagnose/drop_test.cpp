#include "diagnose/drop_test.hpp"

#include "diagnose/residual.hpp"

#include <algorithm>
#include <cmath>
#include <gsl/gsl_cdf.h>
#include <gsl/gsl_randist.h>
#include <gsl/gsl_rng.h>
#include <map>
#include <memory>

namespace mush::diagnose {
namespace {

// An orthonormal basis of the span of A's columns: its thin SVD after each column is scaled to
// unit length (a parameter's units, 1e-7 per unit of a Hele-Shaw coefficient beside O(100) per
// unit of friction, must not decide what counts as spanned), singular values below 1e-10 of
// the largest cut as the observed fit's truncated SVD cuts them.
Eigen::MatrixXd column_basis(const Eigen::MatrixXd& A) {
    if (A.cols() == 0)
        return Eigen::MatrixXd(A.rows(), 0);
    Eigen::MatrixXd unit = A;
    for (Eigen::Index j = 0; j < unit.cols(); ++j) {
        const double norm = unit.col(j).norm();
        if (norm > 0)
            unit.col(j) /= norm;
    }
    const Eigen::JacobiSVD<Eigen::MatrixXd> svd(unit, Eigen::ComputeThinU);
    const Eigen::VectorXd& sv = svd.singularValues();
    Eigen::Index rank = 0;
    while (rank < sv.size() && sv(rank) > 1e-10 * sv(0))
        ++rank;
    return svd.matrixU().leftCols(rank);
}

} // namespace

DropTests::DropTests(const Observables& m, int draws) {
    if (!noise_is_estimated(m) || draws <= 0)
        return;
    draws_ = draws;
    const Eigen::Index n = Eigen::Index(m.size());
    std::map<int, int> index;
    std::vector<double> nu;
    pool_.assign(m.size(), -1);
    for (size_t i = 0; i < m.size(); ++i) {
        if (!(m.noise_dof[i] > 0))
            continue;
        const auto [it, added] = index.emplace(m.noise_pool[i], int(nu.size()));
        if (added) {
            nu.push_back(m.noise_dof[i]);
            centred_.push_back(m.noise_centred.size() == m.size() && m.noise_centred[i]);
            pool_rows_.push_back(0);
        }
        pool_[i] = it->second;
        pool_rows_[size_t(it->second)] += 1;
    }
    pools_ = int(nu.size());
    std::unique_ptr<gsl_rng, decltype(&gsl_rng_free)> rng(gsl_rng_alloc(gsl_rng_mt19937),
                                                          gsl_rng_free);
    gsl_rng_set(rng.get(), 20261225);
    z_.resize(n, draws);
    scale_.resize(pools_, draws);
    for (int d = 0; d < draws; ++d) {
        for (Eigen::Index i = 0; i < n; ++i)
            z_(i, d) = gsl_ran_gaussian_ziggurat(rng.get(), 1.0);
        for (int p = 0; p < pools_; ++p)
            scale_(p, d) = std::sqrt(nu[size_t(p)] / gsl_ran_chisq(rng.get(), nu[size_t(p)]));
    }
}

DropTest DropTests::operator()(const Eigen::MatrixXd& design, int k, double delta,
                               double chi2_after) const {
    DropTest t;
    const int dof_after = int(design.rows() - design.cols());
    if (!drawn()) {
        t.p_noise = gsl_cdf_chisq_Q(delta, k);
        if (dof_after > 0)
            t.p_lack_of_fit =
                chi2_after <= 0
                    ? 0.0
                    : gsl_cdf_fdist_Q((delta / k) / (chi2_after / dof_after), k, dof_after);
        return t;
    }
    // The design is the one observed, weighted by the estimated noise; what is drawn is the
    // residual that noise weighted so would leave: per pool a standard normal over sqrt(u).
    // (Drawing the design's weights too would count the estimate's uncertainty twice: the
    // observed columns carry it already.) The fits are projections onto the columns' spans.
    const Eigen::Index n = design.rows(), c = design.cols(), kf = c - k;
    const Eigen::MatrixXd full_basis = column_basis(design);
    const Eigen::MatrixXd free_basis = column_basis(design.leftCols(kf));
    const double F =
        dof_after > 0 && chi2_after > 0 ? (delta / k) / (chi2_after / dof_after) : HUGE_VAL;
    long beyond_delta = 0, beyond_F = 0;
    Eigen::VectorXd w(n), pool_mean(pools_);
    for (int d = 0; d < draws_; ++d) {
        // A centred pool's noise is its rows' draws less their mean.
        pool_mean.setZero();
        for (Eigen::Index i = 0; i < n; ++i)
            if (pool_[size_t(i)] >= 0 && centred_[size_t(pool_[size_t(i)])])
                pool_mean(pool_[size_t(i)]) += z_(i, d) / pool_rows_[size_t(pool_[size_t(i)])];
        for (Eigen::Index i = 0; i < n; ++i)
            w(i) = pool_[size_t(i)] < 0
                       ? z_(i, d)
                       : (z_(i, d) - pool_mean(pool_[size_t(i)])) * scale_(pool_[size_t(i)], d);
        const double full = (full_basis.transpose() * w).squaredNorm();
        const double free = (free_basis.transpose() * w).squaredNorm();
        const double drop = full - free, after = w.squaredNorm() - full;
        beyond_delta += drop >= delta;
        if (dof_after > 0 && after > 0)
            beyond_F += (drop / k) / (after / dof_after) >= F;
    }
    t.p_noise = double(1 + beyond_delta) / double(1 + draws_);
    if (dof_after > 0)
        t.p_lack_of_fit = double(1 + beyond_F) / double(1 + draws_);
    return t;
}

} // namespace mush::diagnose

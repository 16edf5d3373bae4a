#include "diagnose/drop_test.hpp"

#include "common/error.hpp"
#include "diagnose/residual.hpp"

#include <Eigen/Eigenvalues>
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
    // Pools: their degrees of freedom, whether centred, their rows; one value per pool.
    std::map<int, int> index;
    std::vector<double> nu;
    std::vector<bool> centred;
    std::vector<int> rows, pool(m.size(), -1);
    for (size_t i = 0; i < m.size(); ++i) {
        if (!(m.noise_dof[i] > 0))
            continue;
        const bool c = m.noise_centred.size() == m.size() && m.noise_centred[i];
        const auto [it, added] = index.emplace(m.noise_pool[i], int(nu.size()));
        if (added) {
            nu.push_back(m.noise_dof[i]);
            centred.push_back(c);
            rows.push_back(0);
        } else if (nu[size_t(it->second)] != m.noise_dof[i] || centred[size_t(it->second)] != c) {
            throw RuntimeFailure("diagnose: observable '" + m.labels[i] + "' of noise pool " +
                                 std::to_string(m.noise_pool[i]) +
                                 " declares another noise_dof or centring than the pool's "
                                 "first observable; a pool has one estimate");
        }
        pool[i] = it->second;
        rows[size_t(it->second)] += 1;
    }
    const size_t pools = nu.size();
    std::unique_ptr<gsl_rng, decltype(&gsl_rng_free)> rng(gsl_rng_alloc(gsl_rng_mt19937),
                                                          gsl_rng_free);
    gsl_rng_set(rng.get(), 20261225);
    w_.resize(n, draws);
    if (!m.noise_covariance.empty()) {
        if (m.noise_covariance.size() != m.size() * m.size())
            throw RuntimeFailure("diagnose: the noise covariance has " +
                                 std::to_string(m.noise_covariance.size()) + " entries for " +
                                 std::to_string(m.size()) + " observables (n x n expected)");
        draw_correlated(m, pool, rows, centred, nu, rng.get());
        w_norm2_ = w_.colwise().squaredNorm().transpose();
        return;
    }
    std::vector<double> scale(pools), mean(pools);
    for (int d = 0; d < draws; ++d) {
        for (Eigen::Index i = 0; i < n; ++i)
            w_(i, d) = gsl_ran_gaussian_ziggurat(rng.get(), 1.0);
        for (size_t p = 0; p < pools; ++p)
            scale[p] = std::sqrt(nu[p] / gsl_ran_chisq(rng.get(), nu[p]));
        // A centred pool's rows are deviations from their mean, each scaled by its own spread
        // (a deviation's, what the noise pooled over such rows estimates): their draws less
        // the mean, times sqrt(n / (n - 1)) to unit variance per row.
        std::fill(mean.begin(), mean.end(), 0.0);
        for (Eigen::Index i = 0; i < n; ++i)
            if (pool[size_t(i)] >= 0 && centred[size_t(pool[size_t(i)])])
                mean[size_t(pool[size_t(i)])] += w_(i, d) / rows[size_t(pool[size_t(i)])];
        for (Eigen::Index i = 0; i < n; ++i) {
            const int p = pool[size_t(i)];
            if (p < 0)
                continue;
            const double to_unit = centred[size_t(p)] && rows[size_t(p)] > 1
                                       ? std::sqrt(rows[size_t(p)] / (rows[size_t(p)] - 1.0))
                                       : 1.0;
            w_(i, d) = (w_(i, d) - mean[size_t(p)]) * to_unit * scale[size_t(p)];
        }
    }
    w_norm2_ = w_.colwise().squaredNorm().transpose();
}

void DropTests::draw_correlated(const Observables& m, const std::vector<int>& pool,
                                const std::vector<int>& rows, const std::vector<bool>& centred,
                                const std::vector<double>& nu, gsl_rng* rng) {
    const Eigen::Index n = Eigen::Index(m.size());
    const Eigen::MatrixXd R =
        Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>(
            m.noise_covariance.data(), n, n);
    for (Eigen::Index i = 0; i < n; ++i)
        for (Eigen::Index j = 0; j <= i; ++j)
            if (!(std::abs(R(i, j) - R(j, i)) < 1e-9) || !(R(i, i) > 0))
                throw RuntimeFailure("diagnose: the noise covariance of observable '" +
                                     m.labels[size_t(i)] +
                                     "' is not a covariance matrix's row (positive diagonal, "
                                     "symmetric)");
    const double share = m.noise_residual_share;
    if (!(share >= 0 && share < 1))
        throw RuntimeFailure("diagnose: noise_residual_share " + std::to_string(share) +
                             " is not a share of the residual's variance in [0, 1)");
    // A square root of R: a centred pool's block is singular (its rows sum to zero), so the
    // eigen-decomposition, eigenvalues below zero (round-off) cut.
    const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(R);
    if (eig.info() != Eigen::Success ||
        eig.eigenvalues().minCoeff() < -1e-6 * eig.eigenvalues().cwiseAbs().maxCoeff())
        throw RuntimeFailure("diagnose: the observables' noise covariance is not positive "
                             "semi-definite (smallest eigenvalue " +
                             std::to_string(eig.eigenvalues().minCoeff()) + ")");
    const Eigen::MatrixXd L =
        eig.eigenvectors() * eig.eigenvalues().cwiseMax(0.0).cwiseSqrt().asDiagonal();
    // Per pool the number of noise vectors its estimate pooled: nu over its rows (less one
    // where centred).
    std::vector<int> vectors(nu.size());
    int most = 0;
    for (size_t p = 0; p < nu.size(); ++p) {
        const int per = rows[p] - (centred[p] && rows[p] > 1 ? 1 : 0);
        vectors[p] = int(std::lround(nu[p] / per));
        if (vectors[p] < 1 || std::abs(vectors[p] * per - nu[p]) > 1e-9)
            throw RuntimeFailure("diagnose: a noise pool of " + std::to_string(rows[p]) +
                                 " rows declares " + std::to_string(nu[p]) +
                                 " degrees of freedom, not a whole number of noise vectors");
        most = std::max(most, vectors[p]);
    }
    // Per draw: the floor, per pool the mean square over its rows of `vectors` vectors of
    // correlated noise (the assemblies' deviations, Helmert-rotated to independent vectors);
    // the residual, one more such vector, less the share of it that lies along the floor's
    // first one (the predicting assemblies' mean less the floor's, noise_residual_share); the
    // residual over the square root of its pool's floor.
    Eigen::VectorXd z(n), e(n), first(n), u(Eigen::Index(nu.size()));
    for (int d = 0; d < draws_; ++d) {
        for (Eigen::Index i = 0; i < n; ++i)
            z(i) = gsl_ran_gaussian_ziggurat(rng, 1.0);
        e.noalias() = L * z;
        u.setZero();
        for (int k = 0; k < most; ++k) {
            for (Eigen::Index i = 0; i < n; ++i)
                z(i) = gsl_ran_gaussian_ziggurat(rng, 1.0);
            const Eigen::VectorXd f = L * z;
            if (k == 0)
                first = f;
            for (Eigen::Index i = 0; i < n; ++i) {
                const int p = pool[size_t(i)];
                if (p >= 0 && k < vectors[size_t(p)])
                    u(p) += f(i) * f(i) / (double(vectors[size_t(p)]) * rows[size_t(p)]);
            }
        }
        for (Eigen::Index i = 0; i < n; ++i) {
            const int p = pool[size_t(i)];
            const double r = std::sqrt(1 - share) * e(i) - std::sqrt(share) * first(i);
            w_(i, d) = p >= 0 ? r / std::sqrt(u(p)) : e(i);
        }
    }
}

double DropTests::p_residual(const Eigen::MatrixXd& free_design, double chi2) const {
    if (!drawn())
        throw RuntimeFailure("diagnose: p_residual asked of tests with no draws");
    const Eigen::MatrixXd basis = column_basis(free_design);
    long beyond = 0;
    for (int d = 0; d < draws_; ++d) {
        double fitted = 0;
        for (Eigen::Index j = 0; j < basis.cols(); ++j) {
            const double c = basis.col(j).dot(w_.col(d));
            fitted += c * c;
        }
        beyond += w_norm2_(d) - fitted >= chi2;
    }
    return double(1 + beyond) / double(1 + draws_);
}

DropTest DropTests::operator()(const Eigen::MatrixXd& design, int k, double delta,
                               double chi2_after) const {
    DropTest t;
    const int dof_after = int(design.rows() - design.cols());
    const auto laws = [&] {
        t.p_noise = gsl_cdf_chisq_Q(delta, k);
        if (dof_after > 0)
            t.p_lack_of_fit =
                chi2_after <= 0
                    ? 0.0
                    : gsl_cdf_fdist_Q((delta / k) / (chi2_after / dof_after), k, dof_after);
        return t;
    };
    if (!drawn())
        return laws();
    // The design is the one observed, weighted by the estimated noise; what is drawn is the
    // residual that noise weighted so would leave: per pool a standard normal over sqrt(u).
    // (Drawing the design's weights too would count the estimate's uncertainty twice: the
    // observed columns carry it already.) The fits are projections onto the columns' spans.
    const Eigen::Index kf = design.cols() - k;
    const Eigen::MatrixXd full_basis = column_basis(design);
    const Eigen::MatrixXd free_basis = column_basis(design.leftCols(kf));
    // Columns that add nothing to the span at the design (a signature the free parameters
    // already give, or zero at its linearisation point) leave every draw's drop at 0, and any
    // drop a nonlinear refit finds would beat them all: there the laws, as with known noise.
    if (full_basis.cols() <= free_basis.cols())
        return laws();
    // Per draw its projections' squared norms, by dot products: a matrix product here would run
    // on Eigen's threads, whose blocking may change the last bits with their number, and a
    // count of draws beyond the statistic must not.
    const auto projected = [&](const Eigen::MatrixXd& basis) {
        Eigen::VectorXd out = Eigen::VectorXd::Zero(draws_);
        for (int d = 0; d < draws_; ++d)
            for (Eigen::Index j = 0; j < basis.cols(); ++j) {
                const double c = basis.col(j).dot(w_.col(d));
                out(d) += c * c;
            }
        return out;
    };
    const Eigen::VectorXd full = projected(full_basis), free = projected(free_basis);
    const double F =
        dof_after > 0 && chi2_after > 0 ? (delta / k) / (chi2_after / dof_after) : HUGE_VAL;
    long beyond_delta = 0, beyond_F = 0;
    for (int d = 0; d < draws_; ++d) {
        const double drop = full(d) - free(d), after = w_norm2_(d) - full(d);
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

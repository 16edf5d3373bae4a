#include "diagnose/attribution.hpp"

#include "diagnose/drop_test.hpp"
#include "diagnose/residual.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <gsl/gsl_cdf.h>
#include <gsl/gsl_multifit.h>
#include <limits>
#include <optional>

namespace mush::diagnose {
namespace {

// chi2 after the least-squares fit of r onto the columns of A (both noise-weighted); the
// coefficients of the last `tail` columns are returned in `tail_coef`.
double projected_chi2(const Eigen::MatrixXd& A, const std::vector<double>& r, int tail,
                      std::vector<double>* tail_coef) {
    const size_t n = A.rows(), k = A.cols();
    gsl_matrix* X = gsl_matrix_alloc(n, k);
    gsl_vector* y = gsl_vector_alloc(n);
    gsl_vector* c = gsl_vector_alloc(k);
    gsl_matrix* cov = gsl_matrix_alloc(k, k);
    for (size_t i = 0; i < n; ++i) {
        gsl_vector_set(y, i, r[i]);
        for (size_t j = 0; j < k; ++j)
            gsl_matrix_set(X, i, j, A(i, j));
    }
    gsl_multifit_linear_workspace* w = gsl_multifit_linear_alloc(n, k);
    double chi2 = 0;
    size_t rank = 0;
    // SVD with a relative singular-value cut: a signature the free parameters already span
    // (exactly collinear) then explains nothing instead of producing a huge amplitude.
    gsl_multifit_linear_tsvd(X, y, 1e-10, c, cov, &chi2, &rank, w);
    if (tail_coef) {
        tail_coef->clear();
        for (size_t j = k - tail; j < k; ++j)
            tail_coef->push_back(gsl_vector_get(c, j));
    }
    gsl_multifit_linear_free(w);
    gsl_matrix_free(cov);
    gsl_vector_free(c);
    gsl_vector_free(y);
    gsl_matrix_free(X);
    return chi2;
}

// The same fit with the last `lo.size()` coefficients kept inside [lo, hi] (the candidates'
// physical ranges, relative to their current values; the free parameters' columns before them
// are not bounded). Exact for a convex quadratic: the optimum lies inside one face of the box,
// so every face (each bounded coefficient free, at its lower or at its upper bound) is solved
// and the best feasible one kept; a candidate has one or two parameters, so that is 3^k <= 81
// small fits. The unbounded fit when it is inside (the usual case, and then the same numbers).
double bounded_chi2(const Eigen::MatrixXd& A, const std::vector<double>& r,
                    const std::vector<double>& lo, const std::vector<double>& hi,
                    std::vector<double>* coef) {
    const int k = int(lo.size()), kf = int(A.cols()) - k;
    const auto inside = [&](const std::vector<double>& c) {
        for (int j = 0; j < k; ++j)
            if (!(c[size_t(j)] >= lo[size_t(j)] && c[size_t(j)] <= hi[size_t(j)]))
                return false;
        return true;
    };
    std::vector<double> free_coef;
    const double chi2 = projected_chi2(A, r, k, &free_coef);
    if (inside(free_coef) || k > 4) {
        *coef = free_coef;
        return chi2;
    }
    double best = std::numeric_limits<double>::infinity();
    int faces = 1;
    for (int j = 0; j < k; ++j)
        faces *= 3;
    for (int face = 1; face < faces; ++face) {            // face 0 (all free) is the fit above
        std::vector<int> side(static_cast<size_t>(k), 0); // 0 free, 1 at lo, 2 at hi
        bool finite = true;
        for (int j = 0, f = face; j < k; ++j, f /= 3) {
            side[size_t(j)] = f % 3;
            const double b = side[size_t(j)] == 1 ? lo[size_t(j)] : hi[size_t(j)];
            finite = finite && (side[size_t(j)] == 0 || std::isfinite(b));
        }
        if (!finite)
            continue;
        std::vector<double> rr = r;
        std::vector<int> free_cols;
        std::vector<double> c(size_t(k), 0.0);
        for (int j = 0; j < k; ++j) {
            if (side[size_t(j)] == 0) {
                free_cols.push_back(j);
                continue;
            }
            c[size_t(j)] = side[size_t(j)] == 1 ? lo[size_t(j)] : hi[size_t(j)];
            for (size_t i = 0; i < rr.size(); ++i)
                rr[i] -= A(Eigen::Index(i), kf + j) * c[size_t(j)];
        }
        double chi2_face = 0;
        if (kf + int(free_cols.size()) == 0) {
            for (double v : rr)
                chi2_face += v * v;
        } else {
            Eigen::MatrixXd B(A.rows(), kf + Eigen::Index(free_cols.size()));
            B.leftCols(kf) = A.leftCols(kf);
            for (size_t q = 0; q < free_cols.size(); ++q)
                B.col(kf + Eigen::Index(q)) = A.col(kf + free_cols[q]);
            std::vector<double> fc;
            chi2_face = projected_chi2(B, rr, int(free_cols.size()), &fc);
            for (size_t q = 0; q < free_cols.size(); ++q)
                c[size_t(free_cols[q])] = fc[q];
        }
        if (inside(c) && chi2_face < best) {
            best = chi2_face;
            *coef = c;
        }
    }
    return best;
}

} // namespace

std::vector<Attribution> attribute(const Model& model, const FitResult& current,
                                   const std::vector<int>& active, const AttributionSettings& s,
                                   const DropTests* given_tests) {
    const auto effects = model.candidate_effects();
    const Observables& m = model.measured();
    std::vector<int> inactive;
    for (int k = 0; k < int(effects.size()); ++k)
        if (std::find(active.begin(), active.end(), k) == active.end())
            inactive.push_back(k);

    // Signatures of all inactive candidates from one batch of model runs.
    std::vector<std::pair<int, int>> pairs;
    for (int k : inactive)
        for (int j = 0; j < int(effects[k].parameters.size()); ++j)
            pairs.emplace_back(k, j);
    const Eigen::MatrixXd S = model_jacobian(model, current.config, pairs, current.prediction);
    const auto r = weighted_residual(m, current.prediction); // measured - model, / noise
    double chi2_now = 0;
    for (double v : r)
        chi2_now += v * v;
    // Where the noise floor is itself estimated the tests' distributions are drawn
    // (drop_test.hpp): taken as exact, a 3-member floor let a side wall that picked up noise
    // on a null experiment (truth seed 22) lower chi2 by 33.2 of 107.8 at p 8e-9.
    std::optional<DropTests> own_tests;
    if (!given_tests)
        own_tests.emplace(m, s.null_draws);
    const DropTests& tests = given_tests ? *given_tests : *own_tests;

    auto score = [&](const std::vector<int>& combo) {
        Attribution a;
        a.effects = combo;
        std::vector<int> cols;
        for (int k : combo) {
            a.name += (a.name.empty() ? "" : " + ") + effects[k].name;
            for (size_t c = 0; c < pairs.size(); ++c)
                if (pairs[c].first == k)
                    cols.push_back(int(c));
        }
        a.parameters = int(cols.size());
        const int kf = int(current.weighted_jacobian.cols());
        Eigen::MatrixXd A(m.size(), kf + a.parameters);
        A.leftCols(kf) = current.weighted_jacobian;
        for (int c = 0; c < a.parameters; ++c)
            for (size_t i = 0; i < m.size(); ++i)
                A(i, kf + c) = S(i, cols[c]) / m.noise[i];
        // Each amplitude within its parameter's physical range: a one-sided effect (gravity,
        // a wall's presence) whose signature fits the residual with a negative amplitude
        // explains nothing, as the model (which predicts off below off) says.
        std::vector<double> lo, hi;
        for (int c = 0; c < a.parameters; ++c) {
            const auto [k, j] = pairs[cols[c]];
            const ParameterSpec& ps = effects[k].parameters[size_t(j)];
            lo.push_back(ps.lower - current.config.effects[k][j]);
            hi.push_back(ps.upper - current.config.effects[k][j]);
        }
        // Scores the candidate from the chi2 left with it on.
        auto judge = [&](double chi2_with) {
            a.delta_chi2 = std::max(0.0, chi2_now - chi2_with);
            a.explained_fraction = chi2_now > 0 ? a.delta_chi2 / chi2_now : 0.0;
            const DropTest t = tests(A, a.parameters, a.delta_chi2, chi2_with);
            a.p_value = t.p_noise;
            a.p_lack_of_fit = t.p_lack_of_fit;
            a.significant = a.p_value < s.alpha && a.p_lack_of_fit < s.alpha &&
                            a.explained_fraction >= s.min_explained_fraction;
        };
        // A refit needs more observables than free parameters (a step wedge of 3 steps and 2
        // sets has 6, and the base with two 2-parameter effects 6 too): such a candidate cannot
        // be tested by one and keeps the linear score, whose lack-of-fit test has no degrees of
        // freedom left either (p = 1: not significant).
        const bool refit = s.refit && m.size() > current.values.size() + size_t(a.parameters);
        std::vector<double> coef;
        const double chi2_linear = bounded_chi2(A, r, lo, hi, &coef);
        a.design = A;
        if (!refit)
            judge(chi2_linear);
        for (int c = 0; c < a.parameters; ++c) {
            const auto [k, j] = pairs[cols[c]];
            a.amplitudes.push_back(current.config.effects[k][j] + coef[c]);
        }
        if (refit) {
            Configuration start = current.config;
            std::vector<int> on = active;
            for (int c = 0; c < a.parameters; ++c) {
                const auto [k, j] = pairs[cols[c]];
                start.effects[k][j] = a.amplitudes[c];
            }
            on.insert(on.end(), combo.begin(), combo.end());
            a.fit = fit_model(model, start, on);
            // The linearised start can land in a worse basin; the off start is the other guess.
            FitResult from_off = fit_model(model, current.config, on);
            if (from_off.chi2 < a.fit.chi2)
                a.fit = std::move(from_off);
            a.refitted = true;
            judge(a.fit.chi2);
            a.amplitudes.clear();
            for (int c = 0; c < a.parameters; ++c) {
                const auto [k, j] = pairs[cols[c]];
                a.amplitudes.push_back(a.fit.config.effects[k][j]);
            }
        }
        return a;
    };

    std::vector<Attribution> out;
    for (int size = 1; size <= std::max(1, s.max_combination) && size <= int(inactive.size());
         ++size) {
        std::vector<Attribution> ranked;
        std::vector<int> combo;
        std::function<void(size_t)> choose = [&](size_t from) {
            if (int(combo.size()) == size) {
                ranked.push_back(score(combo));
                return;
            }
            for (size_t i = from; i < inactive.size(); ++i) {
                combo.push_back(inactive[i]);
                choose(i + 1);
                combo.pop_back();
            }
        };
        choose(0);
        std::stable_sort(ranked.begin(), ranked.end(), [](const auto& a, const auto& b) {
            return a.explained_fraction > b.explained_fraction;
        });
        out.insert(out.end(), ranked.begin(), ranked.end());
    }
    return out;
}

} // namespace mush::diagnose

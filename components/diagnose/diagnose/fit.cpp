#include "diagnose/fit.hpp"

#include "common/error.hpp"
#include "diagnose/residual.hpp"

#include <algorithm>
#include <cmath>
#include <gsl/gsl_blas.h>
#include <gsl/gsl_errno.h>
#include <gsl/gsl_multifit_nlinear.h>

namespace mush::diagnose {
namespace {

// The free parameters as (effect, parameter) pairs with their specs; effect -1 = base.
struct FreeParameters {
    std::vector<std::pair<int, int>> index;
    std::vector<ParameterSpec> spec;
    std::vector<std::string> names;
};

FreeParameters free_parameters(const Model& model, const std::vector<int>& active) {
    FreeParameters f;
    const auto base = model.base_parameters();
    for (size_t j = 0; j < base.size(); ++j) {
        f.index.emplace_back(-1, int(j));
        f.spec.push_back(base[j]);
        f.names.push_back("base." + base[j].name);
    }
    const auto effects = model.candidate_effects();
    for (int k : active)
        for (size_t j = 0; j < effects.at(k).parameters.size(); ++j) {
            f.index.emplace_back(k, int(j));
            f.spec.push_back(effects[k].parameters[j]);
            f.names.push_back(effects[k].name + "." + effects[k].parameters[j].name);
        }
    return f;
}

double& slot(Configuration& c, std::pair<int, int> p) {
    return p.first < 0 ? c.base.at(p.second) : c.effects.at(p.first).at(p.second);
}

// Internal coordinates x = (value - reference) / step keep the problem well scaled.
struct Problem {
    const Model* model;
    const Observables* observed; // the measurement and the noise the fit weights by
    const FreeParameters* free;
    Configuration reference;
    Configuration config_at(const gsl_vector* x) const {
        Configuration c = reference;
        for (size_t j = 0; j < free->index.size(); ++j) {
            double& v = slot(c, free->index[j]);
            v = std::clamp(v + free->spec[j].step * gsl_vector_get(x, j), free->spec[j].lower,
                           free->spec[j].upper);
        }
        return c;
    }
};

int residual_f(const gsl_vector* x, void* params, gsl_vector* f) {
    const auto* p = static_cast<const Problem*>(params);
    const auto pred = p->model->predict(p->config_at(x));
    const auto w = weighted_residual(*p->observed, pred);
    for (size_t i = 0; i < w.size(); ++i)
        gsl_vector_set(f, i, -w[i]); // (model - measured) / noise
    return GSL_SUCCESS;
}

int residual_df(const gsl_vector* x, void* params, gsl_matrix* J) {
    const auto* p = static_cast<const Problem*>(params);
    const Configuration c = p->config_at(x);
    const auto pred = p->model->predict(c);
    const Eigen::MatrixXd jac = model_jacobian(*p->model, c, p->free->index, pred);
    const auto& noise = p->observed->noise;
    for (int i = 0; i < jac.rows(); ++i)
        for (int j = 0; j < jac.cols(); ++j)
            gsl_matrix_set(J, i, j, jac(i, j) * p->free->spec[j].step / noise[i]);
    return GSL_SUCCESS;
}

} // namespace

Eigen::MatrixXd model_jacobian(const Model& model, const Configuration& at,
                               const std::vector<std::pair<int, int>>& parameters,
                               const std::vector<double>& prediction_at) {
    const auto base = model.base_parameters();
    const auto effects = model.candidate_effects();
    std::vector<Configuration> shifted;
    std::vector<double> steps;
    for (const auto& p : parameters) {
        const ParameterSpec& s =
            p.first < 0 ? base.at(p.second) : effects.at(p.first).parameters.at(p.second);
        Configuration c = at;
        // The difference stays inside the physical range: forward where the step fits, else
        // towards the side with more room, shortened to it (a presence of 0.5 in [0, 1] with a
        // step of 1 is differenced over [0.5, 1]).
        const double step = s.step * model.jacobian_step_fraction();
        const double v = slot(c, p), up = s.upper - v, down = v - s.lower;
        double h = step;
        if (up < step && (up > 0 || down > 0))
            h = up >= down ? up : -std::min(step, down);
        slot(c, p) += h;
        shifted.push_back(std::move(c));
        steps.push_back(h);
    }
    const auto runs = model.predict_many(shifted);
    Eigen::MatrixXd J(prediction_at.size(), parameters.size());
    for (size_t j = 0; j < parameters.size(); ++j)
        for (size_t i = 0; i < prediction_at.size(); ++i)
            J(i, j) = (runs[j].at(i) - prediction_at[i]) / steps[j];
    return J;
}

FitResult fit_model(const Model& model, const Configuration& start, const std::vector<int>& active,
                    const Observables* against) {
    const Observables& observed = against ? *against : model.measured();
    const FreeParameters free = free_parameters(model, active);
    const size_t n = observed.size(), k = free.index.size();
    if (n <= k)
        throw InputError("diagnose: " + std::to_string(n) + " observables cannot fit " +
                         std::to_string(k) + " free parameters");
    // The fit starts inside the physical range: from a start beyond a bound (a linearised
    // amplitude past it) every step near x = 0 would be clamped to the bound, chi2 flat, and
    // the fit stuck there (a presence in [0, 1] started at 1.4 stayed at 1 with the optimum at
    // 0.8).
    Configuration inside = start;
    for (size_t j = 0; j < k; ++j) {
        double& v = slot(inside, free.index[j]);
        v = std::clamp(v, free.spec[j].lower, free.spec[j].upper);
    }
    Problem problem{&model, &observed, &free, inside};
    // GSL's default handler aborts the process; a failed fit is reported through its status.
    gsl_set_error_handler_off();

    gsl_multifit_nlinear_fdf fdf;
    fdf.f = residual_f;
    fdf.df = residual_df;
    fdf.fvv = nullptr;
    fdf.n = n;
    fdf.p = k;
    fdf.params = &problem;
    gsl_multifit_nlinear_parameters params = gsl_multifit_nlinear_default_parameters();
    gsl_multifit_nlinear_workspace* w =
        gsl_multifit_nlinear_alloc(gsl_multifit_nlinear_trust, &params, n, k);
    gsl_vector* x0 = gsl_vector_calloc(k);
    gsl_multifit_nlinear_init(x0, &fdf, w);
    int info = 0;
    const int status =
        gsl_multifit_nlinear_driver(200, 1e-10, 1e-10, 1e-12, nullptr, nullptr, &info, w);

    FitResult r;
    const gsl_vector* x = gsl_multifit_nlinear_position(w);
    r.config = problem.config_at(x);
    r.prediction = model.predict(r.config);
    r.names = free.names;
    for (size_t j = 0; j < k; ++j) {
        r.values.push_back(slot(r.config, free.index[j]));
        r.units.push_back(free.spec[j].unit);
        r.bound.push_back(free.spec[j].at_bound(r.values.back()) ? free.spec[j].bound_reason
                                                                  : std::string());
    }
    const ResidualSummary res = summarize_residual(observed, r.prediction, int(k));
    r.chi2 = res.chi2;
    r.dof = res.dof;
    r.iterations = int(gsl_multifit_nlinear_niter(w));
    r.converged = status == GSL_SUCCESS;

    // Covariance (J^T J)^-1 of the noise-weighted problem. When the fit is worse than the noise
    // floor says it should be (chi2/dof > 1), the floor underestimates the scatter about this
    // model and the covariance is scaled by chi2/dof, so the uncertainties never claim more
    // than the residual allows.
    gsl_matrix* covar = gsl_matrix_alloc(k, k);
    gsl_matrix* J = gsl_multifit_nlinear_jac(w);
    gsl_multifit_nlinear_covar(J, 0.0, covar);
    const double inflate = std::max(1.0, r.dof > 0 ? r.chi2 / r.dof : 1.0);
    for (size_t j = 0; j < k; ++j)
        r.uncertainty.push_back(free.spec[j].step *
                                std::sqrt(std::max(0.0, gsl_matrix_get(covar, j, j)) * inflate));
    r.weighted_jacobian = Eigen::MatrixXd(n, k);
    for (size_t i = 0; i < n; ++i)
        for (size_t j = 0; j < k; ++j)
            r.weighted_jacobian(i, j) = gsl_matrix_get(J, i, j) / free.spec[j].step;
    gsl_matrix_free(covar);
    gsl_vector_free(x0);
    gsl_multifit_nlinear_free(w);
    return r;
}

} // namespace mush::diagnose

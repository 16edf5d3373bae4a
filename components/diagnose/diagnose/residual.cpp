#include "diagnose/residual.hpp"

#include "common/error.hpp"

#include <cmath>
#include <gsl/gsl_cdf.h>
#include <map>

namespace mush::diagnose {

std::vector<double> weighted_residual(const Observables& m, const std::vector<double>& model) {
    if (model.size() != m.size())
        throw RuntimeFailure("diagnose: the model predicted " + std::to_string(model.size()) +
                             " observables, the measurement has " + std::to_string(m.size()));
    std::vector<double> r(m.size());
    for (size_t i = 0; i < m.size(); ++i) {
        r[i] = (m.values[i] - model[i]) / m.noise[i];
        if (!std::isfinite(r[i]))
            throw RuntimeFailure("diagnose: observable '" + m.labels[i] +
                                 "' has a non-finite residual (model " + std::to_string(model[i]) +
                                 ")");
    }
    return r;
}

double calibrated_chi2(const Observables& m, const std::vector<double>& w) {
    const bool pooled = m.noise_pool.size() == w.size() && m.noise_dof.size() == w.size();
    std::map<int, std::pair<double, int>> pool; // sum of squares, rows
    std::map<int, double> dof;
    double known = 0;
    for (size_t i = 0; i < w.size(); ++i) {
        if (!pooled || !(m.noise_dof[i] > 0)) {
            known += w[i] * w[i];
            continue;
        }
        auto& p = pool[m.noise_pool[i]];
        p.first += w[i] * w[i];
        p.second += 1;
        dof[m.noise_pool[i]] = m.noise_dof[i];
    }
    double total = known;
    for (const auto& [id, p] : pool) {
        const auto [ss, n] = p;
        // ss / n over a noise of nu dof is F(n, nu) distributed under "the residual is noise".
        const double q = gsl_cdf_fdist_Q(ss / n, n, dof[id]);
        // An F far out in its tail (q underflows) is no less than the chi-square it would be
        // with the noise known: F's tail is the heavier one.
        const double z = q > 0 ? gsl_cdf_chisq_Qinv(q, n) : ss;
        total += std::isfinite(z) ? std::min(z, ss) : ss;
    }
    return total;
}

bool noise_is_estimated(const Observables& m) {
    if (m.noise_pool.size() != m.size() || m.noise_dof.size() != m.size())
        return false;
    for (double dof : m.noise_dof)
        if (dof > 0)
            return true;
    return false;
}

ResidualSummary summarize_residual(const Observables& m, const std::vector<double>& model,
                                   int free_parameters) {
    ResidualSummary s;
    const auto w = weighted_residual(m, model);
    s.residual.resize(m.size());
    double e2 = 0, n2 = 0;
    for (size_t i = 0; i < m.size(); ++i) {
        s.residual[i] = m.values[i] - model[i];
        e2 += std::pow(s.residual[i] / m.scale[i], 2);
        n2 += std::pow(m.noise[i] / m.scale[i], 2);
        s.chi2 += w[i] * w[i];
    }
    const double n = double(m.size());
    s.error = std::sqrt(e2 / n);
    s.noise_floor = std::sqrt(n2 / n);
    s.dof = int(m.size()) - free_parameters;
    s.chi2_calibrated = calibrated_chi2(m, w);
    s.p_noise = s.dof > 0 ? gsl_cdf_chisq_Q(s.chi2_calibrated, s.dof) : 0.0;
    return s;
}

} // namespace mush::diagnose

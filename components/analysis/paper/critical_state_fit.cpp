#include "paper/critical_state_fit.hpp"

#include "common/error.hpp"

#include <cmath>
#include <gsl/gsl_fit.h>

namespace mush::analysis::paper {
namespace {
double r_squared(const std::vector<double>& y, double ss_res) {
    double mean = 0;
    for (double v : y)
        mean += v;
    mean /= double(y.size());
    double ss_tot = 0;
    for (double v : y)
        ss_tot += (v - mean) * (v - mean);
    return ss_tot > 0 ? 1 - ss_res / ss_tot : (ss_res == 0 ? 1 : 0);
}
} // namespace

ThroughOriginFit fit_stress_ratio(const std::vector<double>& p, const std::vector<double>& q) {
    if (p.size() != q.size() || p.size() < 2)
        throw InputError("stress-ratio fit: need at least 2 (p', q) points; got " +
                         std::to_string(std::min(p.size(), q.size())));
    double c1 = 0, cov = 0, ss = 0;
    gsl_fit_mul(p.data(), 1, q.data(), 1, p.size(), &c1, &cov, &ss);
    if (!std::isfinite(c1))
        throw InputError("stress-ratio fit: p' is zero at every point");
    ThroughOriginFit f;
    f.slope = c1;
    f.slope_sd = std::sqrt(cov);
    f.r2 = r_squared(q, ss);
    std::vector<double> ratio;
    for (size_t k = 0; k < p.size(); ++k)
        if (p[k] > 0)
            ratio.push_back(q[k] / p[k]);
    if (!ratio.empty()) {
        double mean = 0, var = 0;
        for (double v : ratio)
            mean += v / double(ratio.size());
        for (double v : ratio)
            var += (v - mean) * (v - mean) / double(ratio.size());
        f.ratio_cv = mean != 0 ? std::sqrt(var) / std::fabs(mean) : NAN;
    }
    f.points = int(p.size());
    return f;
}

LogLinearFit fit_critical_state_line(const std::vector<double>& p, const std::vector<double>& e) {
    std::vector<double> x, y;
    for (size_t k = 0; k < p.size() && k < e.size(); ++k)
        if (p[k] > 0 && std::isfinite(e[k])) {
            x.push_back(std::log(p[k]));
            y.push_back(e[k]);
        }
    if (x.size() < 2)
        throw InputError("critical state line: need at least 2 points with p' > 0; got " +
                         std::to_string(x.size()));
    double c0 = 0, c1 = 0, c00 = 0, c01 = 0, c11 = 0, ss = 0;
    gsl_fit_linear(x.data(), 1, y.data(), 1, x.size(), &c0, &c1, &c00, &c01, &c11, &ss);
    LogLinearFit f;
    f.gamma = c0;
    f.lambda = -c1;
    f.gamma_sd = std::sqrt(c00);
    f.lambda_sd = std::sqrt(c11);
    f.r2 = r_squared(y, ss);
    f.points = int(x.size());
    return f;
}

} // namespace mush::analysis::paper

#include "darcy/permeability.hpp"

#include "common/error.hpp"

#include <gsl/gsl_errno.h>
#include <gsl/gsl_interp.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>

namespace mush::darcy {

struct Permeability::Table {
    std::vector<double> eps, log_k; // log(k / d^2)
    gsl_interp* interp = nullptr;
    ~Table() {
        if (interp)
            gsl_interp_free(interp);
    }
    double eval(double e) const {
        const size_t n = eps.size();
        if (e <= eps.front() || e >= eps.back()) { // log-linear from the end segment
            const size_t a = e <= eps.front() ? 0 : n - 2;
            const double slope = (log_k[a + 1] - log_k[a]) / (eps[a + 1] - eps[a]);
            return log_k[a] + slope * (e - eps[a]);
        }
        gsl_interp_accel* none = nullptr; // the lookup is a bisection; tables are short
        return gsl_interp_eval(interp, eps.data(), log_k.data(), e, none);
    }
};

Permeability Permeability::kozeny_carman(double d, double c) {
    if (!(d > 0))
        throw InputError("darcy.grain_diameter must be > 0 m, not " + std::to_string(d));
    if (!(c > 0))
        throw InputError("darcy.kozeny_constant must be > 0, not " + std::to_string(c));
    Permeability p;
    p.d_ = d;
    p.kozeny_ = c;
    p.source_ = "Kozeny-Carman";
    return p;
}

Permeability Permeability::table(std::vector<double> e, std::vector<double> k, double d,
                                 const std::string& source) {
    if (!(d > 0))
        throw InputError("darcy.grain_diameter must be > 0 m, not " + std::to_string(d));
    if (e.size() < 2 || e.size() != k.size())
        throw InputError("permeability table " + source +
                         ": needs at least two rows of 'solid_fraction k_over_d2'");
    for (size_t i = 0; i < e.size(); ++i) {
        if (!(k[i] > 0) || !(e[i] >= 0 && e[i] < 1))
            throw InputError("permeability table " + source + ": row " + std::to_string(i + 1) +
                             " (" + std::to_string(e[i]) + ", " + std::to_string(k[i]) +
                             ") needs 0 <= solid_fraction < 1 and k_over_d2 > 0");
        if (i > 0 && !(e[i] > e[i - 1]))
            throw InputError("permeability table " + source +
                             ": solid fractions must increase (row " + std::to_string(i + 1) + ")");
    }
    auto t = std::make_shared<Table>();
    t->eps = std::move(e);
    for (double v : k)
        t->log_k.push_back(std::log(v));
    const gsl_interp_type* type = t->eps.size() >= 3 ? gsl_interp_steffen : gsl_interp_linear;
    t->interp = gsl_interp_alloc(type, t->eps.size());
    if (gsl_interp_init(t->interp, t->eps.data(), t->log_k.data(), t->eps.size()) != GSL_SUCCESS)
        throw InputError("permeability table " + source + ": GSL could not interpolate it");
    Permeability p;
    p.d_ = d;
    p.table_ = std::move(t);
    p.source_ = source;
    return p;
}

Permeability Permeability::table(const std::string& file, double d) {
    std::ifstream in(file);
    if (!in)
        throw InputError("darcy.permeability_table: cannot read '" + file + "'");
    std::vector<double> e, k;
    std::string line;
    int row = 0;
    while (std::getline(in, line)) {
        ++row;
        const auto hash = line.find('#');
        if (hash != std::string::npos)
            line.erase(hash);
        std::istringstream ss(line);
        double a, b;
        if (!(ss >> a))
            continue;
        if (!(ss >> b))
            throw InputError("darcy.permeability_table '" + file + "' line " + std::to_string(row) +
                             ": expected 'solid_fraction k_over_d2'");
        e.push_back(a);
        k.push_back(b);
    }
    return table(std::move(e), std::move(k), d, file);
}

Permeability::Permeability(const Permeability&) = default;
Permeability& Permeability::operator=(const Permeability&) = default;
Permeability::Permeability(Permeability&&) noexcept = default;
Permeability& Permeability::operator=(Permeability&&) noexcept = default;
Permeability::~Permeability() = default;

double Permeability::operator()(double eps) const {
    const double e = std::clamp(eps, 0.0, max_solid_fraction);
    double k;
    if (table_)
        k = d_ * d_ * std::exp(table_->eval(e));
    else
        k = e > 0 ? d_ * d_ * (1.0 - e) * (1.0 - e) * (1.0 - e) / (kozeny_ * e * e)
                  : std::numeric_limits<double>::infinity();
    return max_permeability > 0 ? std::min(k, max_permeability) : k;
}

std::string Permeability::describe() const {
    std::ostringstream s;
    s << source_ << ", grain diameter " << d_ << " m";
    if (!table_)
        s << ", Kozeny constant " << kozeny_;
    s << ", solid fraction clamped at " << max_solid_fraction;
    if (max_permeability > 0)
        s << ", cap " << max_permeability << " m^2";
    return s.str();
}

} // namespace mush::darcy

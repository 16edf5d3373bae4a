#include "calibration_search.hpp"

#include "common/error.hpp"

#include <cmath>
#include <exception>
#include <gsl/gsl_errno.h>
#include <gsl/gsl_roots.h>
#include <map>
#include <memory>

namespace mush::driver {

namespace {

// What GSL calls: the memoised figure minus the target. An exception (a run that failed)
// cannot cross GSL's C frames: it is kept and the search stops at the next check.
struct Objective {
    const std::function<double(double)>* figure;
    double target;
    std::map<double, double> seen; // x -> figure
    CalibrationSearch* out;
    std::exception_ptr failure;

    double evaluate(double x) {
        if (auto it = seen.find(x); it != seen.end())
            return it->second;
        const double f = (*figure)(x);
        seen[x] = f;
        out->evaluations.push_back({x, f});
        return f;
    }
    static double call(double x, void* self) {
        auto* o = static_cast<Objective*>(self);
        if (o->failure)
            return GSL_NAN;
        try {
            return o->evaluate(x) - o->target;
        } catch (...) {
            o->failure = std::current_exception();
            return GSL_NAN;
        }
    }
};

// GSL's default handler aborts the process; inside the search a GSL error is a status.
struct GslErrorsAsStatus {
    gsl_error_handler_t* previous = gsl_set_error_handler_off();
    ~GslErrorsAsStatus() { gsl_set_error_handler(previous); }
};

} // namespace

void choose_nearest(CalibrationSearch& r, double target) {
    double best = INFINITY;
    for (const auto& e : r.evaluations)
        if (std::abs(e.figure - target) <= best) {
            best = std::abs(e.figure - target);
            r.x = e.x;
            r.figure = e.figure;
        }
}

CalibrationSearch calibrate_scalar(const std::function<double(double)>& figure, double target,
                                   double lower, double upper, double tolerance,
                                   double parameter_tolerance, int max_evaluations) {
    if (!(lower < upper))
        throw InputError("calibration: lower (" + std::to_string(lower) +
                         ") must be below upper (" + std::to_string(upper) + ")");
    if (max_evaluations < 2)
        throw InputError("calibration: max_evaluations must be at least 2 (both ends)");
    CalibrationSearch r;
    r.bracket_lower = lower;
    r.bracket_upper = upper;
    Objective obj{&figure, target, {}, &r, nullptr};
    auto finish = [&](std::string status) {
        r.status = std::move(status);
        choose_nearest(r, target);
        return r;
    };
    const double g_lower = obj.evaluate(lower) - target;
    if (std::abs(g_lower) <= tolerance)
        return finish("converged");
    const double g_upper = obj.evaluate(upper) - target;
    if (std::abs(g_upper) <= tolerance)
        return finish("converged");
    if ((g_lower > 0) == (g_upper > 0))
        return finish("not bracketed");

    GslErrorsAsStatus guard;
    std::unique_ptr<gsl_root_fsolver, void (*)(gsl_root_fsolver*)> solver(
        gsl_root_fsolver_alloc(gsl_root_fsolver_brent), gsl_root_fsolver_free);
    gsl_function fn{&Objective::call, &obj};
    if (gsl_root_fsolver_set(solver.get(), &fn, lower, upper) != GSL_SUCCESS)
        return finish("not bracketed");
    while (int(r.evaluations.size()) < max_evaluations) {
        const size_t made = r.evaluations.size();
        const int rc = gsl_root_fsolver_iterate(solver.get());
        if (obj.failure)
            std::rethrow_exception(obj.failure);
        if (rc != GSL_SUCCESS)
            return finish(std::string("search stopped (GSL: ") + gsl_strerror(rc) + ")");
        const double x = gsl_root_fsolver_root(solver.get());
        r.bracket_lower = gsl_root_fsolver_x_lower(solver.get());
        r.bracket_upper = gsl_root_fsolver_x_upper(solver.get());
        if (std::abs(obj.evaluate(x) - target) <= tolerance)
            return finish("converged");
        // At a bracket as narrow as the doubles allow, Brent's step lands on a value it has
        // already evaluated: no new run is made, so the evaluation count would not end the loop.
        if (r.bracket_upper - r.bracket_lower < parameter_tolerance || r.evaluations.size() == made)
            return finish("bracket closed");
    }
    return finish("max evaluations");
}

} // namespace mush::driver

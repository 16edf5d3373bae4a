#pragma once
// The one-parameter search behind `mush run` of a calibration workflow: the value x of one
// option that brings one figure of a run to its target. Each evaluation is a whole run (a
// sample generated, a shear sheared), so the search is Brent's method (GSL): it needs a bracket
// and few evaluations, and does not assume the figure smooth: a figure measured on a granular
// assembly jumps with x (another assembly settles), so the search also stops when its bracket
// has closed on a jump across the target and says so.
#include <functional>
#include <string>
#include <vector>

namespace mush::driver {

struct CalibrationEvaluation {
    double x = 0;      // the parameter (its own unit)
    double figure = 0; // the figure the run gave (its own unit)
};

struct CalibrationSearch {
    std::vector<CalibrationEvaluation> evaluations; // in the order they were made
    double x = 0; // the evaluation nearest the target (of equals, the latest)
    double figure = 0;
    // The last bracket [lower, upper] of the target (both ends when it was never bracketed).
    double bracket_lower = 0, bracket_upper = 0;
    // "converged" (|figure - target| <= tolerance), "not bracketed" (both ends on one side
    // of the target: no x in [lower, upper] reaches it), "bracket closed" (narrower than the
    // parameter tolerance, or as narrow as the doubles allow, with the figure still off: it jumps
    // across the target), "max evaluations", or "search stopped (GSL: ...)".
    std::string status;
    bool converged() const { return status == "converged"; }
};

// Sets r.x and r.figure to the evaluation nearest the target (of equals, the latest).
void choose_nearest(CalibrationSearch& r, double target);

// Brent's method on figure(x) - target over [lower, upper], both ends evaluated first. Each
// distinct x is evaluated once; at most max_evaluations (>= 2) calls of `figure`, which may
// throw (the exception propagates, the search is abandoned).
CalibrationSearch calibrate_scalar(const std::function<double(double)>& figure, double target,
                                   double lower, double upper, double tolerance,
                                   double parameter_tolerance, int max_evaluations);

} // namespace mush::driver

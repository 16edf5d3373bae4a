#include "grain_liquid/effects.hpp"

#include "common/error.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

namespace mush::diagnose::grain_liquid {

namespace {
// A parameter's physically possible range and why (the fit holds a parameter at its bound).
ParameterSpec bounded(ParameterSpec p, double lower, double upper, std::string reason) {
    p.lower = lower;
    p.upper = upper;
    p.bound_reason = std::move(reason);
    return p;
}
} // namespace

std::vector<EffectDefinition> make_effects(const std::vector<std::string>& names, const Setup& s,
                                           const analysis::ExperimentDeclaration& declared) {
    const double mu = s.viscosity;
    const double pixel_size_m = declared.pixel_size_m;
    // The liquid's gap between the windows is at least the grains' size: a cell narrower than
    // its grains could not hold them. So k = 12 mu / h^2 is at most 12 mu / d^2 (d: the
    // experiment's declared mean grain size). Without this bound the fit once put the side-wall
    // fixture's residual onto a 12 um gap (k = 1.1e8 Pa s/m^2) in a cell of 180 um.
    const double d = declared.mean_grain_size_m;
    const double k_max = d > 0 ? 12 * mu / (d * d) : std::numeric_limits<double>::infinity();
    char k_reason[160];
    std::snprintf(k_reason, sizeof k_reason,
                  "k <= 12 mu / d^2 = %.3g Pa s/m^2: the gap h is at least the mean grain size "
                  "d = %.3g m",
                  k_max, d);
    // A grain-window film thinner than the surfaces' roughness is a solid contact, not a
    // lubricating film: c = 2 mu / h_f <= 2 mu / h_min. The 600-grain speed case (gravity
    // undeclared) was otherwise put down first to c = 4e4 Pa s/m, a film of 85 nm. The
    // signature run stays inside the range.
    const double c_max = 2 * mu / s.min_film_thickness;
    char c_reason[160];
    std::snprintf(c_reason, sizeof c_reason,
                  "c <= 2 mu / h_min = %.3g Pa s/m: a film no thinner than "
                  "grain_liquid.min_film_thickness = %.3g m",
                  c_max, s.min_film_thickness);
    std::vector<EffectDefinition> all = {
        {{"gravity_buoyancy",
          "gravity in the sample plane on the grains' buoyant weight (rho_S - rho_L) V g "
          "along -y (dem.gravity, dem.liquid_density)",
          {bounded({"g", "m/s^2", 0, 0.5,
                    "in-plane gravity: 9.81 m/s^2 x sin(inclination of the cell from horizontal)"},
                   0.0, 9.81, "0 <= g <= 9.81 m/s^2: the in-plane part of gravity")}},
         [](Knobs& k, const std::vector<double>& v) { k.gravity = v[0]; }},
        {{"side_wall",
          "a rigid wall at the sample's left edge (generate.keep_left_wall); presence 0..1, the "
          "observables blended linearly between without and with it",
          {bounded({"presence", "1", 0, 1.0, "1: the wall is there"}, 0.0, 1.0,
                   "0 <= presence <= 1: a wall is there or not")}},
         [](Knobs& k, const std::vector<double>& v) { k.side_wall = v[0] >= 0.5; }, true, true,
         false},
        {{"hele_shaw",
          "through-thickness wall friction on the liquid, -k u with k = 12 mu / h^2 "
          "(lbm.hele_shaw_gap = h)",
          {bounded({"k", "Pa s/m^2", 0, std::min(12 * mu / (200e-6 * 200e-6), k_max),
                    "friction coefficient 12 mu / h^2 (the step is h = 200 um, or the bound)"},
                   0.0, k_max, k_reason)}},
         [mu](Knobs& k, const std::vector<double>& v) {
             k.hele_shaw_gap = v[0] > 0 ? std::sqrt(12 * mu / v[0]) : 0.0;
         }},
        {{"window_friction",
          "grain-window friction F = -c A v of the liquid film between grains and windows "
          "(dem.window_friction)",
          {bounded({"c", "Pa s/m", 0, std::min(5000.0, c_max), "c = 2 mu_L / film thickness"},
                   0.0, c_max, c_reason)}},
         [](Knobs& k, const std::vector<double>& v) { k.window_friction = v[0]; }},
        {{"plate_tilt",
          "the push plate's face turned by an angle (positive: its right end higher), still "
          "driven along +y (shear.plate_tilt); it engages the pack from its higher end",
          {bounded({"angle", "rad", 0, 0.1, "counter-clockwise tilt of the plate face"}, -0.39,
                   0.39, "|angle| <= 0.39 rad: mush-dem's steepest plate")}},
         // mush-dem takes |tilt| <= 0.39 rad: a run the fit asks for beyond (its octave runs at
         // 0.4, 0.8 rad) is made at the limit, so the prediction is flat past it
         [](Knobs& k, const std::vector<double>& v) {
             k.plate_tilt = std::clamp(v[0], -0.39, 0.39);
         },
         true, false},
        {{"sample_drift",
          "the sample drifts relative to the detector by (dx, dy) per frame (imaging)",
          {{"dx", "m/frame", 0, 0.5 * pixel_size_m, "drift along x per frame"},
           {"dy", "m/frame", 0, 0.5 * pixel_size_m, "drift along y (up) per frame"}}},
         [](Knobs& k, const std::vector<double>& v) {
             k.drift_x = v[0];
             k.drift_y = v[1];
         },
         false, false},
    };
    std::vector<EffectDefinition> out;
    for (const auto& n : names) {
        // The pipeline registers the frames on declared markers, members included: a trial
        // drift would be taken out again, its signature zero.
        if (n == "sample_drift" && !declared.fiducials.empty())
            throw InputError("grain_liquid.candidates: 'sample_drift' cannot be fitted when the "
                             "experiment declares [fiducials]: the frames are registered on "
                             "them and the drift is measured (summary.json "
                             "experiment_drift_x_m, experiment_drift_y_m); leave it out");
        bool found = false;
        std::string known;
        for (const auto& e : all) {
            known += (known.empty() ? "" : ", ") + e.spec.name;
            if (e.spec.name == n) {
                out.push_back(e);
                found = true;
            }
        }
        if (!found)
            throw InputError("grain_liquid.candidates: '" + n + "' is not a known effect (" +
                             known + ")");
    }
    return out;
}

} // namespace mush::diagnose::grain_liquid

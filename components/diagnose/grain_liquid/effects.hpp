#pragma once
// The candidate effects of the grain-liquid model: each is an option of the component it belongs
// to, with its parameters (SI), its off value and the step its signature run takes.
//   gravity_buoyancy  g (m/s^2): gravity along -y on the buoyant weight (rho_S - rho_L) V g of
//                     each grain (mush-dem dem.gravity + dem.liquid_density; the liquid is
//                     denser than the solid in Al-Cu, so the grains float up)
//   side_wall         presence (1): a rigid wall at the sample's left edge (mush-dem
//                     generate.keep_left_wall); on/off, its signature blended linearly
//   hele_shaw         k = 12 mu / h^2 (Pa s/m^2): through-thickness wall friction on the liquid,
//                     -12 mu u / h^2 (mush-lbm / mush-darcy lbm.hele_shaw_gap = h)
//   window_friction   c (Pa s/m): grain-window friction F = -c A v (mush-dem dem.window_friction)
//   plate_tilt        angle (rad): the push plate's face tilted, still driven along +y (mush-dem
//                     shear.plate_tilt); two-sided, piecewise linear on each side
//   sample_drift      dx, dy (m per frame): the sample moves relative to the detector (imaging;
//                     analysis synth `drifted`); no coupled run needed
// Dose decay (a falling beam current) is not a candidate: the dose normalisation on the
// window-only rows takes it out of both experiment and model (analyse_experiment).
#include "diagnose/model.hpp"
#include "experiment/radiograph_experiment.hpp"
#include "grain_liquid/member.hpp"

#include <functional>
#include <string>
#include <vector>

namespace mush::diagnose::grain_liquid {

struct EffectDefinition {
    EffectSpec spec;
    // Sets the effect in the knobs from its parameter values (off values: no change).
    std::function<void(Knobs&, const std::vector<double>&)> apply;
    bool needs_run = true; // false: imaging only (the base run is re-imaged)
    bool one_sided = true; // amplitudes below the off value act as off
    // Piecewise linear through runs at 1, 2, 4, ... steps (a two-sided effect: on each side,
    // runs at -1, -2, -4, ... steps below off); false: linear in the one signature (side_wall:
    // presence is on/off, its runs beyond 1 would be the same wall).
    bool piecewise = true;
};

// The definitions named in `names`, in that order; InputError names an unknown one. The
// experiment's declaration sets the scale of sample_drift (its pixel) and the physical bound of
// hele_shaw (its mean grain size).
std::vector<EffectDefinition> make_effects(const std::vector<std::string>& names, const Setup& s,
                                           const analysis::ExperimentDeclaration& declared);

} // namespace mush::diagnose::grain_liquid

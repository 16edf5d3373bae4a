#pragma once
// One contact model: a normal law, the shear spring (k_s = k_n,e / kappa) with Coulomb friction
// and the rolling resistance. The simulation holds one model per kind of pair.
#include "contact/normal_law.hpp"
#include "contact/rolling_resistance.hpp"
#include "contact/shear_coulomb.hpp"

#include <memory>

namespace mush::dem {

struct ContactModel {
    std::shared_ptr<const NormalLaw> normal;
    ShearCoulomb shear;
    RollingResistance rolling;

    // kappa: normal-to-shear stiffness ratio (Table 3: 2.0).
    ContactModel(std::shared_ptr<const NormalLaw> law, double kappa, double friction,
                 double rolling_coefficient)
        : normal(std::move(law)), shear(normal->elastic_stiffness() / kappa, friction),
          rolling(rolling_coefficient) {}
};

// The kinds of pair the simulation tells apart (Table 3 gives each its own stiffness).
enum class PairKind : uint8_t {
    GrainGrain = 0,  // elastic-plastic law (k_n,e, k_n,p, U_y)
    Membrane = 1,    // any circle-circle pair with a membrane body in it: linear k_n,mem
    GrainWall = 2,   // linear k_n,g-w
    Count = 3
};

} // namespace mush::dem

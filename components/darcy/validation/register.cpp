#include "validation/register.hpp"

#include "validation/cases.hpp"

namespace mush::darcy {

void register_validation(mush::validation::Registry& r) {
    r.add(validation_cases::column());
    r.add(validation_cases::pressure_diffusion());
    r.add(validation_cases::moving_pack());
    r.add(validation_cases::permeability());
    r.add(validation_cases::hele_shaw());
}

} // namespace mush::darcy

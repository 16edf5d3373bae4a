#include "validation/register.hpp"

#include "validation/cases.hpp"

namespace mush::lbm {

void register_validation(mush::validation::Registry& r) {
    using namespace validation_cases;
    r.add(poiseuille());
    r.add(couette());
    r.add(taylor_green());
    r.add(permeability());
    r.add(moving_disk());
    r.add(cylinder_2d1());
    r.add(hele_shaw());
    r.add(mrt());
}

} // namespace mush::lbm

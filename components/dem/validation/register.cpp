#include "validation/register.hpp"

#include "validation/cases.hpp"

namespace mush::dem {

void register_validation(mush::validation::Registry& r) {
    r.add(cases::normal_impact());
    r.add(cases::plastic_cycle());
    r.add(cases::oblique_impact());
    r.add(cases::rolling_decay());
    r.add(cases::clump_mass());
    r.add(cases::energy());
    cases::add_generation_cases(r);
    r.add(cases::critical_state());
    r.add(cases::critical_state_paper_friction());
}

} // namespace mush::dem

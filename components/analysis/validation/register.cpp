#include "validation/register.hpp"

#include "validation/cases.hpp"

namespace mush::analysis {

void register_validation(mush::validation::Registry& registry) {
    using namespace validation_cases;
    registry.add(dic_sample5());
    registry.add(dic_sample14());
    registry.add(rolling_ball());
    registry.add(xip_roundtrip());
}

} // namespace mush::analysis

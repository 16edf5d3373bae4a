#pragma once
// Validation cases of the imaging component (`mush validate imaging.*`).
#include "common/validation.hpp"

namespace mush::analysis {

void register_validation(mush::validation::Registry& registry);

} // namespace mush::analysis

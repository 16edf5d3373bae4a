#pragma once
// The DEM component's physics validation cases (`mush validate dem.*`, `mush-dem validate`).
#include "common/validation.hpp"

namespace mush::dem {

void register_validation(mush::validation::Registry& registry);

} // namespace mush::dem

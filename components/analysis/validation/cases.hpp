#pragma once
// One function per validation case (one file each); register.cpp lists them.
#include "common/validation.hpp"

#include <filesystem>

namespace mush::analysis::validation_cases {

mush::validation::Case dic_sample5();
mush::validation::Case dic_sample14();
mush::validation::Case rolling_ball();
mush::validation::Case xip_roundtrip();

// The shared test data folder: $MUSH_DATA_DIR, else $MUSH_SOURCE_DIR/../shared/data, else the
// path configured at build time. InputError if it does not hold `sub`.
std::filesystem::path data_dir(const std::string& sub);

} // namespace mush::analysis::validation_cases

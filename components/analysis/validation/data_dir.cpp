#include "common/error.hpp"
#include "validation/cases.hpp"

#include <cstdlib>

namespace mush::analysis::validation_cases {

std::filesystem::path data_dir(const std::string& sub) {
    std::filesystem::path base;
    if (const char* d = std::getenv("MUSH_DATA_DIR"))
        base = d;
    else if (const char* s = std::getenv("MUSH_SOURCE_DIR"))
        base = std::filesystem::path(s) / ".." / "shared" / "data";
    else
        base = MUSH_ANALYSIS_DATA_DIR;
    const auto p = base / sub;
    if (!std::filesystem::exists(p))
        throw InputError("test data '" + p.string() +
                         "' not found; set MUSH_DATA_DIR to the shared data folder");
    return p;
}

} // namespace mush::analysis::validation_cases

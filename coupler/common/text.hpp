#pragma once
// Small text helpers that several executables share.
#include <string>
#include <vector>

namespace mush {

// "a, b,,c " -> {"a", "b", "c"}: items of a comma-separated option value, trimmed, empty ones
// dropped.
std::vector<std::string> split_list(const std::string& s);

// FNV-1a of `text` as 16 hex digits: a stable fingerprint of what a run or stage was asked to
// do, so that a later run can tell whether an output it finds was made from the same input.
std::string fingerprint(const std::string& text);

} // namespace mush

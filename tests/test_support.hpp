#pragma once
// Small helpers shared by tests that run mush's executables as a user would.
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <unistd.h>

namespace mush::test {

// The folder of the running test executable: every mush executable is built beside it.
inline std::filesystem::path bin_dir() {
    char buf[4096];
    ssize_t n = ::readlink("/proc/self/exe", buf, sizeof buf - 1);
    buf[n > 0 ? n : 0] = '\0';
    return std::filesystem::path(buf).parent_path();
}

inline std::string slurp(const std::filesystem::path& p) {
    std::ifstream in(p);
    std::stringstream ss;
    ss << in.rdbuf();
    return ss.str();
}

} // namespace mush::test

#pragma once
// Small helpers shared by tests that run mush's executables as a user would.
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <sys/types.h>
#include <unistd.h>
#include <vector>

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

// Live (not zombie) children of `parent` whose command name is `comm`, from /proc.
inline std::vector<pid_t> children(pid_t parent, const std::string& comm) {
    std::vector<pid_t> out;
    for (auto& e : std::filesystem::directory_iterator("/proc")) {
        std::string name = e.path().filename();
        if (name.find_first_not_of("0123456789") != std::string::npos)
            continue;
        std::ifstream st(e.path() / "stat");
        std::string line;
        if (!std::getline(st, line))
            continue;
        auto l = line.find('('), r = line.rfind(')');
        if (l == std::string::npos || r == std::string::npos || r + 2 >= line.size())
            continue;
        std::istringstream rest(line.substr(r + 2));
        char state = 0;
        pid_t ppid = 0;
        rest >> state >> ppid;
        if (ppid == parent && line.substr(l + 1, r - l - 1) == comm && state != 'Z')
            out.push_back(std::stoi(name));
    }
    return out;
}

} // namespace mush::test

#include "child_process.hpp"

#include "common/error.hpp"

#include <cerrno>
#include <cstdio>
#include <spawn.h>
#include <sys/wait.h>

extern char** environ;

namespace mush::driver {

int run_foreground(const std::vector<std::string>& argv_s) {
    std::vector<char*> argv;
    for (const auto& s : argv_s)
        argv.push_back(const_cast<char*>(s.c_str()));
    argv.push_back(nullptr);
    std::fflush(nullptr);
    pid_t pid = -1;
    if (::posix_spawn(&pid, argv[0], nullptr, nullptr, argv.data(), environ) != 0)
        throw RuntimeFailure("cannot start " + argv_s[0]);
    int status = 0;
    while (::waitpid(pid, &status, 0) < 0)
        if (errno != EINTR)
            throw RuntimeFailure("lost the child process " + argv_s[0]);
    if (WIFEXITED(status))
        return WEXITSTATUS(status);
    return 128 + WTERMSIG(status);
}

} // namespace mush::driver

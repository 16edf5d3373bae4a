#include "process.hpp"

#include "common/error.hpp"

#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstring>
#include <deque>
#include <fcntl.h>
#include <fstream>
#include <spawn.h>
#include <sys/wait.h>
#include <thread>
#include <unistd.h>

extern char** environ;

namespace mush::coupler {

ChildProcess::ChildProcess(std::string role, const std::vector<std::string>& argv,
                           const std::string& console_path)
    : role_(std::move(role)), console_(console_path), exe_(argv.empty() ? "" : argv[0]) {
    posix_spawn_file_actions_t fa;
    posix_spawn_file_actions_init(&fa);
    posix_spawn_file_actions_addopen(&fa, STDOUT_FILENO, console_path.c_str(),
                                     O_WRONLY | O_CREAT | O_APPEND, 0644);
    posix_spawn_file_actions_adddup2(&fa, STDOUT_FILENO, STDERR_FILENO);
    posix_spawn_file_actions_addclose(&fa, STDIN_FILENO);
    std::vector<char*> args;
    std::vector<std::string> copy = argv;
    for (auto& a : copy)
        args.push_back(a.data());
    args.push_back(nullptr);
    int rc = posix_spawnp(&pid_, args[0], &fa, nullptr, args.data(), environ);
    posix_spawn_file_actions_destroy(&fa);
    if (rc != 0)
        throw RuntimeFailure("cannot start the " + role_ + " component '" + argv[0] +
                             "': " + std::strerror(rc));
}

ChildProcess::ChildProcess(ChildProcess&& o) noexcept
    : role_(std::move(o.role_)), console_(std::move(o.console_)), exe_(std::move(o.exe_)),
      pid_(o.pid_), ended_(o.ended_), status_(o.status_) {
    o.pid_ = -1;
}

ChildProcess& ChildProcess::operator=(ChildProcess&& o) noexcept {
    if (this != &o) {
        stop(0.2);
        role_ = std::move(o.role_);
        console_ = std::move(o.console_);
        exe_ = std::move(o.exe_);
        pid_ = o.pid_;
        ended_ = o.ended_;
        status_ = o.status_;
        o.pid_ = -1;
    }
    return *this;
}

ChildProcess::~ChildProcess() {
    stop(0.5);
}

bool ChildProcess::running() {
    if (pid_ <= 0 || ended_)
        return false;
    int st = 0;
    pid_t r = ::waitpid(pid_, &st, WNOHANG);
    if (r == pid_) {
        ended_ = true;
        status_ = st;
        return false;
    }
    return true;
}

bool ChildProcess::wait_exit(double timeout_s) {
    auto t0 = std::chrono::steady_clock::now();
    while (running()) {
        if (std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() >
            timeout_s)
            return false;
        std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    return ended_ && WIFEXITED(status_) && WEXITSTATUS(status_) == 0;
}

void ChildProcess::stop(double grace_s) {
    if (pid_ <= 0 || !running())
        return;
    ::kill(pid_, SIGCONT); // a stopped (hung) child must be able to die
    ::kill(pid_, SIGTERM);
    if (!wait_exit(grace_s) && running()) {
        ::kill(pid_, SIGKILL);
        int st = 0;
        if (::waitpid(pid_, &st, 0) == pid_) {
            ended_ = true;
            status_ = st;
        }
    }
}

std::string ChildProcess::describe() const {
    if (!ended_)
        return "running";
    if (WIFEXITED(status_))
        return "exited with status " + std::to_string(WEXITSTATUS(status_));
    if (WIFSIGNALED(status_))
        return "killed by signal " + std::to_string(WTERMSIG(status_)) + " (" +
               strsignal(WTERMSIG(status_)) + ")";
    return "ended (status " + std::to_string(status_) + ")";
}

std::string ChildProcess::console_tail(size_t lines) const {
    std::ifstream in(console_);
    std::deque<std::string> last;
    std::string l;
    while (std::getline(in, l)) {
        last.push_back(l);
        if (last.size() > lines)
            last.pop_front();
    }
    std::string out;
    for (const auto& x : last)
        out += "    | " + x + "\n";
    return out;
}

} // namespace mush::coupler

#pragma once
// Child processes of the coupler: started with posix_spawn, watched with waitpid(WNOHANG), and
// stopped (SIGTERM, then SIGKILL) when the run ends or another component fails.
#include <string>
#include <sys/types.h>
#include <vector>

namespace mush::coupler {

class ChildProcess {
  public:
    ChildProcess() = default;
    // Starts `argv[0]` with its stdout and stderr appended to `console_path`.
    ChildProcess(std::string role, const std::vector<std::string>& argv,
                 const std::string& console_path);
    ChildProcess(ChildProcess&& o) noexcept;
    ChildProcess& operator=(ChildProcess&& o) noexcept;
    ~ChildProcess();

    const std::string& role() const { return role_; }
    const std::string& executable_name() const { return exe_; }
    pid_t pid() const { return pid_; }
    // Non-blocking: true while it runs. Once it has ended, describe() says how.
    bool running();
    // Waits up to `timeout_s` for a normal exit; returns true if it exited with status 0.
    bool wait_exit(double timeout_s);
    // SIGTERM, a grace period, then SIGKILL; always reaps.
    void stop(double grace_s = 1.0);
    // "exited with status 3", "killed by signal 9 (Killed)", "running".
    std::string describe() const;
    const std::string& console() const { return console_; }
    // The last lines of its console output, for error messages.
    std::string console_tail(size_t lines = 8) const;

  private:
    std::string role_, console_, exe_;
    pid_t pid_ = -1;
    bool ended_ = false;
    int status_ = 0;
};

} // namespace mush::coupler

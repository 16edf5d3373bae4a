#pragma once
// The fault matrix's harness: runs many small coupled runs (mush-couple with the test peers
// peer-dem and peer-lbm), a few at a time, each with one fault injected into one process at a
// chosen coupling step through MUSH_FAULT_INJECT (coupler/exchange/fault_injection.hpp), and
// records what every process did: exit status, output, when each ended.
//
// The test process makes itself a child subreaper, so that components orphaned by a dead coupler
// become its children: it can then tell a component that exited from one still running, and
// reap it.
#include "test_support.hpp"

#include <chrono>
#include <csignal>
#include <cstdlib>
#include <ctime>
#include <fcntl.h>
#include <filesystem>
#include <fstream>
#include <map>
#include <string>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <thread>
#include <unistd.h>
#include <vector>

namespace mush::faults {

namespace fs = std::filesystem;

inline double realtime() {
    timespec t{};
    clock_gettime(CLOCK_REALTIME, &t);
    return t.tv_sec + t.tv_nsec * 1e-9;
}

// The small coupled case: 4 free disks over a 32 x 32 lattice, 30 coupling steps, a coordinated
// checkpoint every 5 steps, a hung process reported after `timeout_s`.
constexpr long case_steps = 30;
constexpr long case_checkpoint_every = 5;

inline void write_case(const fs::path& ini, double timeout_s) {
    fs::path bin = mush::test::bin_dir();
    std::ofstream(ini) << "[components]\ndem = " << (bin / "peer-dem").string()
                       << "\nlbm = " << (bin / "peer-lbm").string()
                       << "\n[coupling]\nsteps = " << case_steps
                       << "\nn_sub = 10\ndt = 1e-4\ntimeout_s = " << timeout_s
                       << "\ncheckpoint_every = " << case_checkpoint_every
                       << "\n[lattice]\nnx = 32\nny = 32\ndx = 4e-5\n"
                          "[dem]\nbodies_x = 2\nbodies_y = 2\nradius = 1e-4\nspacing = 4e-4\n"
                          "origin = 3e-4\nvx = 1e-3\nvy = 4e-4\n[lbm]\ngamma = 1e6\n";
}

struct Trial {
    std::string victim; // program name: peer-dem, peer-lbm or mush-couple
    std::string fault;  // kill, stop or abort
    long step = 0;      // coupling step of the fault
    fs::path dir;       // trial directory; the run is dir/run

    // Filled in by run_trials.
    pid_t coupler = -1;
    int coupler_status = -1;     // raw waitpid status
    bool coupler_ended = false;  // by itself (not killed by the harness)
    double coupler_end_time = 0; // realtime
    double all_gone_time = 0;    // realtime when no process of the trial was left
    double fault_time = 0;       // realtime the victim printed (from its own message)
    bool timed_out = false;      // the harness had to kill something after the deadline
    std::string output;          // the coupler's stdout + stderr
    std::string dem_console, lbm_console;
};

// Live (not zombie) processes whose command line mentions `needle` (the trial directory + '/').
inline std::vector<pid_t> processes_mentioning(const std::string& needle) {
    std::vector<pid_t> out;
    for (auto& e : fs::directory_iterator("/proc")) {
        std::string name = e.path().filename();
        if (name.find_first_not_of("0123456789") != std::string::npos)
            continue;
        // A process that exits between open and read makes the read fail with ESRCH, which
        // libstdc++'s filebuf throws through istreambuf_iterator: such a process is gone.
        std::string cmd, line;
        try {
            std::ifstream cl(e.path() / "cmdline");
            cmd.assign(std::istreambuf_iterator<char>(cl), std::istreambuf_iterator<char>());
            if (cmd.find(needle) == std::string::npos)
                continue;
            std::ifstream st(e.path() / "stat");
            std::getline(st, line);
        } catch (const std::ios_base::failure&) {
            continue;
        }
        auto r = line.rfind(')');
        if (r != std::string::npos && r + 2 < line.size() && line[r + 2] == 'Z')
            continue;
        out.push_back(std::stoi(name));
    }
    return out;
}

// The state letter of /proc/<pid>/stat (R, S, T for stopped, Z), or 0 if it is gone.
inline char process_state(pid_t pid) {
    std::ifstream st("/proc/" + std::to_string(pid) + "/stat");
    std::string line;
    if (!std::getline(st, line))
        return 0;
    auto r = line.rfind(')');
    return r != std::string::npos && r + 2 < line.size() ? line[r + 2] : 0;
}

// The realtime stamp of the victim's MUSH_FAULT_INJECT line in `text`, 0 if none.
inline double fault_stamp(const std::string& text) {
    auto p = text.find("MUSH_FAULT_INJECT:");
    if (p == std::string::npos)
        return 0;
    auto q = text.find("(realtime ", p);
    return q == std::string::npos ? 0 : std::atof(text.c_str() + q + 10);
}

inline pid_t start_coupler(const fs::path& dir, const std::vector<std::string>& args,
                           const std::string& fault_spec) {
    pid_t pid = fork();
    if (pid == 0) {
        int fd = open((dir / "out.txt").c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
        dup2(fd, 1);
        dup2(fd, 2);
        if (fault_spec.empty())
            unsetenv("MUSH_FAULT_INJECT");
        else
            setenv("MUSH_FAULT_INJECT", fault_spec.c_str(), 1);
        std::string exe = (mush::test::bin_dir() / "mush-couple").string();
        std::vector<char*> argv{exe.data()};
        std::vector<std::string> copy = args;
        for (auto& a : copy)
            argv.push_back(a.data());
        argv.push_back(nullptr);
        execv(exe.c_str(), argv.data());
        _exit(127);
    }
    return pid;
}

// Runs `trials`, `parallel` at a time. A trial ends when its coupler has ended and no process
// mentioning its directory is left; a coupler that stopped itself (SIGSTOP) is killed by the
// harness once its components are gone (what a user would do), and anything still alive
// `deadline_s` after the start is killed and the trial marked timed out.
inline void run_trials(std::vector<Trial>& trials, double timeout_s, size_t parallel,
                       double deadline_s = 30.0) {
    prctl(PR_SET_CHILD_SUBREAPER, 1);
    std::map<pid_t, size_t> by_pid;
    std::vector<double> started(trials.size(), 0);
    size_t next = 0, active = 0, done = 0;
    std::vector<bool> finished(trials.size(), false);
    while (done < trials.size()) {
        while (active < parallel && next < trials.size()) {
            Trial& t = trials[next];
            fs::remove_all(t.dir);
            fs::create_directories(t.dir);
            write_case(t.dir / "case.ini", timeout_s);
            t.coupler = start_coupler(
                t.dir, {(t.dir / "case.ini").string(), "--out=" + (t.dir / "run").string()},
                t.victim + ":" + std::to_string(t.step) + ":" + t.fault);
            by_pid[t.coupler] = next;
            started[next] = realtime();
            ++next;
            ++active;
        }
        // Reap everything: couplers (recorded) and orphaned components (only reaped).
        int st = 0;
        for (pid_t p; (p = waitpid(-1, &st, WNOHANG)) > 0;) {
            auto it = by_pid.find(p);
            if (it != by_pid.end()) {
                Trial& t = trials[it->second];
                if (t.coupler_status == -1) {
                    t.coupler_status = st;
                    t.coupler_end_time = realtime();
                    t.coupler_ended = true;
                }
            }
        }
        for (size_t i = 0; i < next; ++i) {
            Trial& t = trials[i];
            if (finished[i])
                continue;
            auto alive = processes_mentioning(t.dir.string() + "/");
            bool coupler_alive = t.coupler_status == -1;
            bool components_alive = alive.size() > (coupler_alive ? 1u : 0u);
            if (coupler_alive && !components_alive && t.fault == "stop" &&
                t.victim == "mush-couple" && process_state(t.coupler) == 'T') {
                // The stopped coupler's components have given up on it: end it as a user would.
                t.all_gone_time = realtime();
                kill(t.coupler, SIGKILL);
                continue; // reaped next round
            }
            if (realtime() - started[i] > deadline_s) {
                t.timed_out = true;
                for (pid_t p : alive)
                    kill(p, SIGKILL);
                // Give up on it a little later whatever happens, so that the matrix always ends.
                if (realtime() - started[i] < deadline_s + 5)
                    continue;
            } else if (coupler_alive || !alive.empty()) {
                continue;
            }
            if (t.all_gone_time == 0)
                t.all_gone_time = realtime();
            finished[i] = true;
            --active;
            ++done;
            t.output = mush::test::slurp(t.dir / "out.txt");
            t.dem_console = mush::test::slurp(t.dir / "run" / "dem" / "console.txt");
            t.lbm_console = mush::test::slurp(t.dir / "run" / "lbm" / "console.txt");
            const std::string& victim_text = t.victim == "mush-couple" ? t.output
                                             : t.victim == "peer-dem"  ? t.dem_console
                                                                       : t.lbm_console;
            t.fault_time = fault_stamp(victim_text);
        }
        std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    int st = 0;
    while (waitpid(-1, &st, WNOHANG) > 0) {
    }
}

// Shared-memory segments of the run whose coupler had pid `coupler`.
inline int segments_of(pid_t coupler) {
    int n = 0;
    std::string prefix = "mush." + std::to_string(coupler) + ".";
    for (auto& e : fs::directory_iterator("/dev/shm"))
        n += e.path().filename().string().rfind(prefix, 0) == 0;
    return n;
}

// Runs mush-couple without a fault once per entry of `runs` (directory, arguments), `parallel`
// at a time, to its end; returns the exit codes (128 + signal for a signal).
inline std::vector<int>
run_to_end(const std::vector<std::pair<fs::path, std::vector<std::string>>>& runs,
           size_t parallel = 1) {
    std::vector<int> codes(runs.size(), -1);
    for (size_t first = 0; first < runs.size(); first += parallel) {
        std::vector<pid_t> pids;
        for (size_t i = first; i < std::min(runs.size(), first + parallel); ++i) {
            fs::create_directories(runs[i].first);
            pids.push_back(start_coupler(runs[i].first, runs[i].second, ""));
        }
        for (size_t k = 0; k < pids.size(); ++k) {
            int st = 0;
            while (waitpid(pids[k], &st, 0) < 0 && errno == EINTR) {
            }
            codes[first + k] = WIFEXITED(st) ? WEXITSTATUS(st) : 128 + WTERMSIG(st);
        }
    }
    // Orphans cannot occur here (the couplers end normally), but reap any stray child.
    while (waitpid(-1, nullptr, WNOHANG) > 0) {
    }
    return codes;
}

} // namespace mush::faults

// Faults injected into the real components (mush-dem, mush-lbm) of a small coupled case, at a
// random moment of the coupled loop: SIGKILL and SIGSTOP. The coupler must end within seconds,
// name the component and how it failed, stop the other one and leave no segment behind.
#include "test_support.hpp"

#include <catch2/catch.hpp>
#include <chrono>
#include <csignal>
#include <fcntl.h>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <sys/wait.h>
#include <thread>
#include <unistd.h>

namespace fs = std::filesystem;
using clk = std::chrono::steady_clock;

namespace {
using mush::test::children;

struct Outcome {
    int status = -1;
    double seconds_after_fault = 1e9;
    std::string output;
    bool others_left = true;
    pid_t coupler = 0; // its shared-memory segments are named "mush.<coupler>.<message>"
};

Outcome inject(const std::string& victim, int sig, double timeout_s, unsigned seed) {
    fs::path dir =
        fs::temp_directory_path() /
        ("mush-faults-" + victim + "-" + std::to_string(sig) + "-" + std::to_string(getpid()));
    fs::remove_all(dir);
    fs::create_directories(dir);
    fs::path log = dir / "out.txt";
    pid_t coupler = fork();
    if (coupler == 0) {
        int fd = open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
        dup2(fd, 1);
        dup2(fd, 2);
        std::string exe = (mush::test::bin_dir() / "mush-couple").string();
        std::string ini = std::string(MUSH_SOURCE_DIR_FOR_TESTS) + "/workflows/examples/coupled_C_small.ini";
        std::string out = "--out=" + (dir / "run").string();
        std::string to = "--coupling.timeout_s=" + std::to_string(timeout_s);
        execl(exe.c_str(), exe.c_str(), ini.c_str(), out.c_str(), to.c_str(),
              "--coupling.steps=100000", "--dem:sample.scale=0.15", static_cast<char*>(nullptr));
        _exit(127);
    }
    Outcome o;
    o.coupler = coupler;
    // Wait until the coupled loop runs (the sample exists), then a random moment more.
    auto t0 = clk::now();
    int early = 0;
    while (!fs::exists(dir / "run" / "dem" / "sample.h5") &&
           std::chrono::duration<double>(clk::now() - t0).count() < 120 &&
           waitpid(coupler, &early, WNOHANG) == 0)
        std::this_thread::sleep_for(std::chrono::milliseconds(20));
    std::mt19937 rng(seed);
    std::this_thread::sleep_for(std::chrono::milliseconds(300 + rng() % 1200));
    auto victims = children(coupler, victim);
    if (victims.empty()) {
        kill(coupler, SIGKILL);
        waitpid(coupler, nullptr, 0);
        o.output = "no " + victim + " child found\n" + mush::test::slurp(log);
        return o;
    }
    auto t_fault = clk::now();
    kill(victims.front(), sig);
    int st = 0;
    while (waitpid(coupler, &st, WNOHANG) == 0) {
        if (std::chrono::duration<double>(clk::now() - t_fault).count() > 60) {
            kill(coupler, SIGKILL);
            waitpid(coupler, &st, 0);
            break;
        }
        std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    o.seconds_after_fault = std::chrono::duration<double>(clk::now() - t_fault).count();
    o.status = WIFEXITED(st) ? WEXITSTATUS(st) : 128 + WTERMSIG(st);
    o.output = mush::test::slurp(log);
    o.others_left =
        !children(coupler, "mush-dem").empty() || !children(coupler, "mush-lbm").empty();
    if (sig == SIGSTOP)
        kill(victims.front(), SIGKILL), kill(victims.front(), SIGCONT);
    return o;
}

// The segments a coupler left behind. Only its own: other coupled runs (tests beside this one
// under ctest -j) create and remove theirs at any moment.
int segments_of(pid_t coupler) {
    const std::string prefix = "mush." + std::to_string(coupler) + ".";
    int n = 0;
    for (auto& e : fs::directory_iterator("/dev/shm"))
        n += e.path().filename().string().rfind(prefix, 0) == 0;
    return n;
}
} // namespace

TEST_CASE("SIGKILL of the real DEM, then of the real LBM, at a random step") {
    unsigned seed = 11;
    for (std::string victim : {"mush-dem", "mush-lbm"}) {
        Outcome o = inject(victim, SIGKILL, 10.0, seed++);
        INFO(o.output);
        CHECK(o.status == 1);
        CHECK(o.seconds_after_fault < 5.0);
        std::string role = victim == "mush-dem" ? "dem" : "lbm";
        CHECK(o.output.find("the " + role + " component") != std::string::npos);
        CHECK(o.output.find("signal 9") != std::string::npos);
        CHECK(o.output.find("at coupling step") != std::string::npos);
        CHECK_FALSE(o.others_left);
        CHECK(segments_of(o.coupler) == 0);
    }
}

TEST_CASE("a hung real LBM (SIGSTOP) is reported after the configured timeout") {
    Outcome o = inject("mush-lbm", SIGSTOP, 2.0, 5);
    INFO(o.output);
    CHECK(o.status == 1);
    CHECK(o.seconds_after_fault >= 2.0);
    CHECK(o.seconds_after_fault < 6.0);
    CHECK(o.output.find("the lbm component") != std::string::npos);
    CHECK(o.output.find("stopped answering") != std::string::npos);
}

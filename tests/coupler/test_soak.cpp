// A long run in miniature: 10,000 coupling steps of a small coupled case (the test peers). The
// resident memory of the coupler and of both components, sampled while the run goes on, must
// not grow, and no shared-memory segment may be left behind.
#include "test_support.hpp"

#include <catch2/catch.hpp>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <map>
#include <sys/wait.h>
#include <thread>
#include <unistd.h>
#include <vector>

namespace fs = std::filesystem;

namespace {
long rss_kib(pid_t pid) {
    std::ifstream in("/proc/" + std::to_string(pid) + "/status");
    std::string key;
    long value = -1;
    while (in >> key)
        if (key == "VmRSS:") {
            in >> value;
            return value;
        }
    return -1;
}

int mush_segments() {
    int n = 0;
    for (auto& e : fs::directory_iterator("/dev/shm"))
        n += e.path().filename().string().rfind("mush.", 0) == 0;
    return n;
}
} // namespace

TEST_CASE("10,000 coupling steps: memory of every process stays flat") {
    int segments_before = mush_segments();
    fs::path dir = fs::temp_directory_path() / ("mush-soak-" + std::to_string(getpid()));
    fs::remove_all(dir);
    fs::create_directories(dir);
    std::ofstream(dir / "case.ini")
        << "[components]\ndem = " << (mush::test::bin_dir() / "peer-dem").string()
        << "\nlbm = " << (mush::test::bin_dir() / "peer-lbm").string()
        << "\n[coupling]\nsteps = 10000\nn_sub = 2\ndt = 1e-4\n[lattice]\nnx = 64\nny = 64\n"
        << "dx = 4e-5\n[dem]\nbodies_x = 6\nbodies_y = 6\nradius = 8e-5\nspacing = 3e-4\n"
        << "origin = 4e-4\n";
    pid_t pid = fork();
    if (pid == 0) {
        std::string exe = (mush::test::bin_dir() / "mush-couple").string();
        std::string ini = (dir / "case.ini").string(), out = "--out=" + (dir / "run").string();
        freopen((dir / "out.txt").c_str(), "w", stdout);
        freopen((dir / "out.txt").c_str(), "a", stderr);
        execl(exe.c_str(), exe.c_str(), ini.c_str(), out.c_str(), static_cast<char*>(nullptr));
        _exit(127);
    }
    // Samples of every process, every 50 ms until the run ends. The early figure is the sample a
    // quarter of the way through (start-up allocations done), so the test does not depend on
    // how fast the machine runs the 10,000 steps (a fast CI machine ran them in 1.7 s). The late
    // figure is the sample nine tenths of the way through: the very last one can fall in the
    // peers' shutdown after "stop" (final output, library teardown), where both peers' RSS steps
    // up once by 0.2-0.7 MiB (sampled every 5 ms: always within the last 10 ms of the run), which
    // is not growth over the steps. A CI run failed on exactly that (lbm 14828 -> 15344 KiB).
    std::vector<std::map<std::string, long>> taken;
    int st = 0;
    while (waitpid(pid, &st, WNOHANG) == 0) {
        std::map<std::string, long> now{{"coupler", rss_kib(pid)}};
        for (auto c : mush::test::children(pid, "peer-dem"))
            now["dem"] = rss_kib(c);
        for (auto c : mush::test::children(pid, "peer-lbm"))
            now["lbm"] = rss_kib(c);
        if (now.size() == 3 && now["dem"] > 0 && now["lbm"] > 0 && now["coupler"] > 0)
            taken.push_back(now);
        std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
    const int samples = static_cast<int>(taken.size());
    std::map<std::string, std::pair<long, long>> first_last; // role -> (early, late) KiB
    if (samples > 0)
        for (auto& sample : taken.back()) {
            const std::string& role = sample.first;
            first_last[role] = {taken[samples / 4].at(role), taken[samples * 9 / 10].at(role)};
        }
    INFO(mush::test::slurp(dir / "out.txt"));
    REQUIRE(WIFEXITED(st));
    REQUIRE(WEXITSTATUS(st) == 0);
    REQUIRE(samples >= 8);
    for (auto& [role, fl] : first_last) {
        INFO(role << ": " << fl.first << " KiB early, " << fl.second << " KiB late, " << samples
                  << " samples");
        CHECK(fl.second <= fl.first * 1.01 + 64); // 1%, and one 64 KiB arena of slack
    }
    CHECK(mush_segments() <= segments_before);
}

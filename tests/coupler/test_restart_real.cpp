// Restart with the real components: a coupled run of the small sample-C case killed (SIGKILL of
// mush-dem) after a coordinated checkpoint, resumed with --restart, ends in the same state, bit for
// bit, as the same run left alone; in the serial and in the parallel coupling scheme.
#include "common/h5io.hpp"
#include "test_support.hpp"

#include <catch2/catch.hpp>
#include <chrono>
#include <csignal>
#include <fcntl.h>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <sys/wait.h>
#include <thread>
#include <unistd.h>
#include <vector>

namespace fs = std::filesystem;

namespace {
const std::vector<std::string> common_args{"--coupling.steps=300",
                                           "--coupling.checkpoint_every=100",
                                           "--dem:sample.scale=0.15", "--lbm:run.output_every=100"};

pid_t start(const fs::path& run, const fs::path& log, const std::string& scheme) {
    std::vector<std::string> args{(mush::test::bin_dir() / "mush-couple").string(),
                                  std::string(MUSH_SOURCE_DIR_FOR_TESTS) +
                                      "/workflows/examples/coupled_C_small.ini",
                                  "--out=" + run.string(), "--coupling.scheme=" + scheme};
    args.insert(args.end(), common_args.begin(), common_args.end());
    pid_t pid = fork();
    if (pid == 0) {
        int fd = open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
        dup2(fd, 1);
        dup2(fd, 2);
        std::vector<char*> argv;
        for (auto& a : args)
            argv.push_back(a.data());
        argv.push_back(nullptr);
        execv(argv[0], argv.data());
        _exit(127);
    }
    return pid;
}

pid_t child_named(pid_t parent, const std::string& comm) {
    auto c = mush::test::children(parent, comm);
    return c.empty() ? -1 : c.front();
}

fs::path last_snapshot(const fs::path& dir) {
    fs::path best;
    for (auto& e : fs::directory_iterator(dir))
        if (e.path().filename().string().rfind("snapshot_", 0) == 0 &&
            e.path().filename() > best.filename())
            best = e.path();
    return best;
}
} // namespace

namespace {
void check_resumed_run_is_bitwise_equal(const std::string& scheme) {
    fs::path base = fs::temp_directory_path() /
                    ("mush-restart-real-" + scheme + "-" + std::to_string(getpid()));
    fs::remove_all(base);
    fs::create_directories(base);
    // The uninterrupted run.
    pid_t whole = start(base / "whole", base / "whole.txt", scheme);
    int st = 0;
    waitpid(whole, &st, 0);
    INFO(mush::test::slurp(base / "whole.txt"));
    REQUIRE(WIFEXITED(st));
    REQUIRE(WEXITSTATUS(st) == 0);

    // The same run, killed once the checkpoint of step 100 is consistent.
    pid_t broken = start(base / "broken", base / "broken.txt", scheme);
    auto t0 = std::chrono::steady_clock::now();
    while (!fs::exists(base / "broken" / "checkpoints" / "latest.json") &&
           std::chrono::steady_clock::now() - t0 < std::chrono::seconds(120))
        std::this_thread::sleep_for(std::chrono::milliseconds(5));
    pid_t dem = child_named(broken, "mush-dem");
    REQUIRE(dem > 0);
    kill(dem, SIGKILL);
    waitpid(broken, &st, 0);
    REQUIRE(WIFEXITED(st));
    REQUIRE(WEXITSTATUS(st) == 1);

    std::string cmd = (mush::test::bin_dir() / "mush-couple").string() + " --restart " +
                      (base / "broken").string() + " > " + (base / "resume.txt").string() + " 2>&1";
    int rc = std::system(cmd.c_str());
    INFO(mush::test::slurp(base / "resume.txt"));
    REQUIRE(WIFEXITED(rc));
    REQUIRE(WEXITSTATUS(rc) == 0);

    // Grains: the last snapshot of both runs (same step), every body, bit for bit.
    fs::path a = last_snapshot(base / "whole" / "dem"), b = last_snapshot(base / "broken" / "dem");
    REQUIRE(a.filename() == b.filename());
    auto fa = mush::h5::open_file(a), fb = mush::h5::open_file(b);
    for (const char* ds :
         {"bodies/position", "bodies/velocity", "bodies/angle", "bodies/angular_velocity"})
        CHECK(mush::h5::read<double>(fa, ds) == mush::h5::read<double>(fb, ds));
    // Liquid and coupling history: the series of the coupler, line for line.
    CHECK(mush::test::slurp(base / "whole" / "coupling.dat") ==
          mush::test::slurp(base / "broken" / "coupling.dat"));
}
} // namespace

TEST_CASE("a killed coupled run resumed from its checkpoint ends bitwise equal") {
    check_resumed_run_is_bitwise_equal("serial");
}

// The parallel scheme's DEM takes each step with the liquid's forces of the step before: those
// of the checkpointed step travel with the checkpoint, so the resumed run takes the same ones.
TEST_CASE("the parallel scheme resumed from its checkpoint ends bitwise equal") {
    check_resumed_run_is_bitwise_equal("parallel");
}

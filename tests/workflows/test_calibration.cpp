// The calibration workflow (`mush run` of kind = calibration): the one-parameter search on
// functions whose root is known, then the driver end to end on paper case C's generation at a
// small scale (a few seconds a run).
#include "../../workflows/driver/calibration_search.hpp"
#include "common/error.hpp"
#include "test_support.hpp"

#include <catch2/catch.hpp>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <sys/wait.h>
#include <unistd.h>

namespace fs = std::filesystem;
using mush::driver::calibrate_scalar;

TEST_CASE("the search finds the root of a smooth figure in few evaluations, each x once") {
    int calls = 0;
    // A packing fraction that falls with friction: 0.905 at 0, 0.765 at 0.8.
    auto f = [&](double x) {
        ++calls;
        return 0.765 + 0.14 * std::exp(-6 * x) - 0.14 * std::exp(-4.8) * x / 0.8;
    };
    const auto r = calibrate_scalar(f, 0.89, 0.0, 0.8, 1e-4, 1e-6, 12);
    CHECK(r.status == "converged");
    CHECK(std::abs(r.figure - 0.89) <= 1e-4);
    CHECK(std::abs(f(r.x) - 0.89) <= 1e-4);
    CHECK(int(r.evaluations.size()) == calls - 1);
    CHECK(r.evaluations.size() <= 8);
    CHECK(r.evaluations[0].x == 0.0);
    CHECK(r.evaluations[1].x == 0.8);
}

TEST_CASE("the search says when no value reaches the target, and when the figure jumps") {
    auto falling = [](double x) { return 0.914 - 0.1 * x; };
    const auto nb = calibrate_scalar(falling, 0.92, 0.0, 0.8, 1e-3, 1e-3, 8);
    CHECK(nb.status == "not bracketed");
    CHECK(nb.evaluations.size() == 2);
    CHECK(nb.x == 0.0); // the nearer end
    // a step across the target at x = 0.3: no x gives it, the bracket closes on the step
    auto step = [](double x) { return x < 0.3 ? 0.90 : 0.88; };
    const auto jump = calibrate_scalar(step, 0.89, 0.0, 0.8, 1e-3, 1e-3, 40);
    CHECK(jump.status == "bracket closed");
    CHECK(jump.bracket_lower < 0.3);
    CHECK(jump.bracket_upper >= 0.3);
    CHECK(jump.bracket_upper - jump.bracket_lower < 1e-3);
    CHECK(std::abs(jump.x - 0.3) < 1e-3); // of the equally near, the latest: beside the step
    const auto capped = calibrate_scalar(step, 0.89, 0.0, 0.8, 1e-3, 1e-9, 5);
    CHECK(capped.status == "max evaluations");
    CHECK(capped.evaluations.size() == 5);
    CHECK_THROWS_AS(calibrate_scalar(falling, 0.9, 0.5, 0.5, 1e-3, 1e-3, 8), mush::InputError);
}

TEST_CASE("a run that fails ends the search with its error") {
    auto failing = [](double x) -> double {
        if (x > 0.5)
            throw mush::RuntimeFailure("the run at x failed");
        return 0.9 - 0.1 * x;
    };
    CHECK_THROWS_AS(calibrate_scalar(failing, 0.88, 0.0, 0.4 + 0.4, 1e-4, 1e-6, 8),
                    mush::RuntimeFailure);
}

namespace {
std::pair<int, std::string> mush_cmd(const std::string& args) {
    const fs::path log =
        fs::temp_directory_path() / ("mush-calibration-" + std::to_string(getpid()) + ".txt");
    const std::string cmd =
        (mush::test::bin_dir() / "mush").string() + " " + args + " > " + log.string() + " 2>&1";
    const int st = std::system(cmd.c_str());
    std::ifstream in(log);
    std::stringstream ss;
    ss << in.rdbuf();
    return {WIFEXITED(st) ? WEXITSTATUS(st) : -1, ss.str()};
}
} // namespace

TEST_CASE("mush run calibrates paper case C's generation friction to a packing fraction") {
    const fs::path out =
        fs::temp_directory_path() / ("mush-calibration-" + std::to_string(getpid()));
    fs::remove_all(out);
    const std::string ini = std::string(MUSH_WORKFLOWS) + "/calibration/packing.ini";
    const std::string common = ini + " --calibration.workflows=../paper/C.ini" +
                               " --calibration.upper=0.3" +
                               " --calibration.overrides=--dem:sample.scale=0.25";
    auto [rc, text] =
        mush_cmd("run " + common + " --calibration.targets=0.89 --out " + (out / "ok").string());
    INFO(text);
    REQUIRE(rc == 0);
    const auto j = nlohmann::json::parse(std::ifstream(out / "ok" / "summary.json"));
    const auto& c = j["cases"][0];
    CHECK(c["status"] == "converged");
    const double value = c["value"].get<double>(), achieved = c["achieved"].get<double>();
    std::printf("calibrated C at scale 0.25: friction %.4g gives %.4f in %zu runs\n", value,
                achieved, c["evaluations"].size());
    CHECK(std::abs(achieved - 0.89) <= 0.003);
    CHECK(value > 0.0);
    CHECK(value < 0.3);
    // The figure is the generated sample's, re-read from the run the summary names.
    const auto last = nlohmann::json::parse(
        std::ifstream(out / "ok" / c["evaluations"].back()["run"].get<std::string>() / "generate" /
                      "summary.json"));
    bool found = false;
    for (const auto& e : c["evaluations"])
        found = found || e["figure"].get<double>() ==
                             last["figures"]["packing_fraction_measurement_circles"].get<double>();
    CHECK(found);
    for (const char* f : {"calibration.dat", "calibration.h5", "calibrated.txt", "log.txt"})
        CHECK(fs::exists(out / "ok" / f));
    // Again: every evaluation is reused, the answer the same.
    auto [rc2, text2] =
        mush_cmd("run " + common + " --calibration.targets=0.89 --out " + (out / "ok").string());
    CHECK(rc2 == 0);
    CHECK(text2.find("stage generate reused") != std::string::npos);
    CHECK(text2.find("stage generate ->") == std::string::npos);
    const auto j2 = nlohmann::json::parse(std::ifstream(out / "ok" / "summary.json"));
    CHECK(j2["cases"][0]["value"].get<double>() == value);

    // A target above the frictionless pack: not bracketed, said with both ends, exit 1.
    auto [rc3, text3] =
        mush_cmd("run " + common + " --calibration.targets=0.95 --out " + (out / "high").string());
    CHECK(rc3 == 1);
    CHECK(text3.find("not bracketed") != std::string::npos);
    CHECK(text3.find("no value of dem:generate.friction in [0, 0.3] reaches it") !=
          std::string::npos);
    // An override of what the calibration sets is refused.
    auto [rc6, text6] = mush_cmd("run " + ini + " --calibration.workflows=../paper/C.ini" +
                                 " --calibration.targets=0.89 \"--calibration.overrides=" +
                                 "--dem:generate.friction=0.1\" --out " + (out / "bad3").string());
    CHECK(rc6 == 2);
    CHECK(text6.find("sets what the calibration sets") != std::string::npos);
    // Bad input names the key.
    auto [rc4, text4] = mush_cmd("run " + common + " --calibration.targets=0.89,0.9 --out " +
                                 (out / "bad").string());
    CHECK(rc4 == 2);
    CHECK(text4.find("calibration.targets has 2 values for 1 calibration.workflows") !=
          std::string::npos);
    auto [rc5, text5] =
        mush_cmd("run " + common + " --calibration.targets=0.89" +
                 " --calibration.figure=generate:nonsense --out " + (out / "bad2").string());
    CHECK(rc5 == 2);
    CHECK(text5.find("'nonsense' is not a number") != std::string::npos);
    fs::remove_all(out);
}

TEST_CASE("a bracket as narrow as the doubles allow ends the search, run or no run") {
    // A step across the target on [0, 1e14] with a parameter tolerance far below the doubles'
    // spacing there: Brent's step lands on values it has evaluated and makes no new run.
    auto step = [](double x) { return x < 3e13 ? 0.90 : 0.88; };
    const auto r = calibrate_scalar(step, 0.89, 0.0, 1e14, 1e-3, 1e-3, 100);
    CHECK(r.status == "bracket closed");
    CHECK(r.evaluations.size() < 100);
}

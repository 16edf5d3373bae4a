// Opening an experiment for its options only (`mush diagnose --help --experiment DIR`): the
// effective INI, no model. Building a grain-liquid model analyses the experiment and runs the
// base ensemble; before session 14 `--help` did that (and stopped on a member-size refusal).
#include "common/error.hpp"
#include "diagnose/experiment.hpp"

#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>
#include <unistd.h>

namespace fs = std::filesystem;
using namespace mush::diagnose;

namespace {
fs::path grain_liquid_experiment() {
    const fs::path dir =
        fs::temp_directory_path() / ("mush_test_options_" + std::to_string(::getpid()));
    fs::create_directories(dir);
    std::ofstream(dir / "experiment.ini") << "[experiment]\nkind = grain_liquid\n";
    return dir;
}
} // namespace

TEST_CASE("the options of a grain-liquid experiment come without building its model",
          "[experiment]") {
    const fs::path dir = grain_liquid_experiment();
    const fs::path cache = dir / "cache";
    const OpenedExperiment e = open_experiment(
        dir, "", {"--grain_liquid.jobs=3", "--grain_liquid.cache=" + cache.string()}, dir,
        /*build_model=*/false);
    CHECK(e.kind == "grain_liquid");
    CHECK(e.model == nullptr);
    CHECK(e.effective_ini.find("[grain_liquid]") != std::string::npos);
    CHECK(e.effective_ini.find("jobs = 3") != std::string::npos);
    CHECK_FALSE(fs::exists(cache)); // no member was run, no cache made
    // The keys are still checked: a misspelt one is an error, as on a real run.
    CHECK_THROWS_AS(open_experiment(dir, "", {"--grain_liquid.jbos=3"}, dir, false),
                    mush::InputError);
    fs::remove_all(dir);
}

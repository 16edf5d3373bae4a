// The `mush` driver as a user meets it: exit codes and messages of run, list, validate.
#include "test_support.hpp"

#include <catch2/catch.hpp>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <sys/wait.h>
#include <unistd.h>

namespace fs = std::filesystem;

namespace {
fs::path bin() {
    return mush::test::bin_dir();
}

std::pair<int, std::string> run(const std::string& args) {
    fs::path out = fs::temp_directory_path() / ("mush-driver-" + std::to_string(getpid()) + ".txt");
    std::string cmd = (bin() / "mush").string() + " " + args + " > " + out.string() + " 2>&1";
    int st = std::system(cmd.c_str());
    std::ifstream in(out);
    std::stringstream ss;
    ss << in.rdbuf();
    return {WIFEXITED(st) ? WEXITSTATUS(st) : -1, ss.str()};
}

fs::path write(const std::string& name, const std::string& text) {
    fs::path p =
        fs::temp_directory_path() / ("mush-driver-" + std::to_string(getpid()) + "-" + name);
    std::ofstream(p) << text;
    return p;
}
} // namespace

TEST_CASE("version and help") {
    auto [rc, out] = run("--version");
    CHECK(rc == 0);
    CHECK(out.find("mush 0.") != std::string::npos);
    CHECK(out.find("git ") != std::string::npos);
    CHECK(run("--help").first == 0);
    CHECK(run("frobnicate").first == 2);
}

TEST_CASE("mush run refuses bad workflow files with the file and the key") {
    auto [rc1, o1] = run("run /nonexistent/x.ini");
    CHECK(rc1 == 2);
    CHECK(o1.find("/nonexistent/x.ini") != std::string::npos);
    fs::path nokind = write("nokind.ini", "[workflow]\ndescription = x\n");
    auto [rc2, o2] = run("run " + nokind.string());
    CHECK(rc2 == 2);
    CHECK(o2.find("missing [workflow] kind") != std::string::npos);
    fs::path badkind = write("badkind.ini", "[workflow]\nkind = teleport\n");
    auto [rc3, o3] = run("run " + badkind.string());
    CHECK(rc3 == 2);
    CHECK(o3.find("'teleport' is not known") != std::string::npos);
    fs::path badkey = write("badkey.ini", "[workflow]\nkind = coupled\ncolour = red\n");
    auto [rc4, o4] = run("run " + badkey.string());
    CHECK(rc4 == 2);
    CHECK(o4.find("workflow.colour") != std::string::npos);
}

TEST_CASE("mush list names every shipped workflow with its kind") {
    auto [rc, out] = run("list");
    CHECK(rc == 0);
    for (auto& e : fs::recursive_directory_iterator(MUSH_WORKFLOWS))
        if (e.path().extension() == ".ini")
            CHECK(out.find(fs::relative(e.path(), MUSH_WORKFLOWS).string()) != std::string::npos);
}

TEST_CASE("mush validate writes the report in the agreed JSON shape") {
    fs::path json =
        fs::temp_directory_path() / ("mush-validate-" + std::to_string(getpid()) + ".json");
    auto [rc, out] = run("validate dem.clump_mass --exact --json " + json.string());
    INFO(out);
    REQUIRE(rc == 0);
    CHECK(out.find("1 passed, 0 failed") != std::string::npos);
    nlohmann::json j = nlohmann::json::parse(std::ifstream(json));
    REQUIRE(j["cases"].size() == 1);
    const auto& c = j["cases"][0];
    CHECK(c["name"] == "dem.clump_mass");
    CHECK(c["pass"] == true);
    CHECK(c["wall_s"].is_number());
    REQUIRE(!c["metrics"].empty());
    for (const auto& m : c["metrics"])
        for (const char* key : {"name", "value", "reference", "tolerance", "unit"})
            CHECK(m.contains(key));
}

TEST_CASE("mush validate refuses unknown cases and options") {
    CHECK(run("validate no.such.case").first == 2);
    CHECK(run("validate --bogus").first == 2);
    auto [rc, out] = run("validate --list");
    CHECK(rc == 0);
}

TEST_CASE("mush run reuses a stage with the same input and clears one it reruns") {
    // A generate-only run of sample C at a tenth of its size (about 50 grains, a second).
    const fs::path out =
        fs::temp_directory_path() / ("mush-driver-stages-" + std::to_string(getpid()));
    fs::remove_all(out);
    const std::string base = "run " + std::string(MUSH_WORKFLOWS) + "/paper/C.ini --out " +
                             out.string() +
                             " --workflow.stages=generate --dem:sample.scale=0.1 "
                             "--dem:generate.initial_packing=0.3 "
                             "--dem:generate.measurement_circles=20";
    auto [rc1, o1] = run(base);
    INFO(o1);
    REQUIRE(rc1 == 0);
    REQUIRE(fs::exists(out / "generate" / "sample.h5"));
    std::ofstream(out / "generate" / "left_over.txt") << "from an earlier run\n";

    auto [rc2, o2] = run(base);
    INFO(o2);
    REQUIRE(rc2 == 0);
    CHECK(o2.find("stage generate reused") != std::string::npos);
    CHECK(fs::exists(out / "generate" / "left_over.txt"));

    // Other input: the stage reruns in a cleared folder, so no file of the old run is mixed in.
    auto [rc3, o3] = run(base + " --dem:sample.seed=2");
    INFO(o3);
    REQUIRE(rc3 == 0);
    CHECK(o3.find("stage generate reused") == std::string::npos);
    CHECK_FALSE(fs::exists(out / "generate" / "left_over.txt"));
    CHECK(fs::exists(out / "generate" / "sample.h5"));
    CHECK(fs::exists(out / "generate" / "dem.ini"));
    fs::remove_all(out);
}

TEST_CASE("mush run: a value after a space, a stray word, a stage made by another build, and "
          "a later stage left out") {
    const fs::path out =
        fs::temp_directory_path() / ("mush-driver-stale-" + std::to_string(getpid()));
    fs::remove_all(out);
    // `--key value` is `--key=value` (the driver and the stages read the same).
    const std::string base = "run " + std::string(MUSH_WORKFLOWS) + "/paper/C.ini --out " +
                             out.string() +
                             " --workflow.stages=generate --dem:sample.scale 0.1 "
                             "--dem:generate.initial_packing 0.3 "
                             "--dem:generate.measurement_circles=20";
    auto [rc1, o1] = run(base);
    INFO(o1);
    REQUIRE(rc1 == 0);
    CHECK(nlohmann::json::parse(std::ifstream(out / "generate" / "stage.json"))["argv"].dump().find(
              "--sample.scale=0.1\"") != std::string::npos);
    auto [rc2, o2] = run(base + " stray");
    CHECK(rc2 != 0);
    CHECK(o2.find("'stray': mush run takes one workflow file") != std::string::npos);
    // Reused from another build: said, not redone.
    const fs::path stamp = out / "generate" / "stage.json";
    auto js = nlohmann::json::parse(std::ifstream(stamp));
    js["build"] = "0000000";
    std::ofstream(stamp) << js.dump();
    auto [rc3, o3] = run(base);
    INFO(o3);
    CHECK(rc3 == 0);
    CHECK(o3.find("stage generate reused") != std::string::npos);
    CHECK(o3.find("was made by the build of git 0000000") != std::string::npos);
    // An analyse folder left from an earlier run is removed when the stage it came from is
    // redone without it, and its figures are not this run's.
    fs::create_directories(out / "analyse");
    std::ofstream(out / "analyse" / "summary.json") << R"({"figures": {"eps_vol_final": 1}})";
    auto [rc4, o4] = run(base + " --dem:sample.seed=3");
    INFO(o4);
    REQUIRE(rc4 == 0);
    CHECK_FALSE(fs::exists(out / "analyse"));
    CHECK_FALSE(nlohmann::json::parse(std::ifstream(out / "summary.json")).contains("figures"));
    fs::remove_all(out);
}

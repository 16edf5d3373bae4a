// mush-couple with the test peers as real, separate processes: the coupled answer against its
// closed form, and faults (crash, kill, hang) reported quickly, naming the component.
#include "test_support.hpp"

#include <catch2/catch.hpp>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <sys/wait.h>
#include <thread>
#include <unistd.h>

namespace fs = std::filesystem;

namespace {
fs::path bin() {
    return mush::test::bin_dir();
}

struct Result {
    int status;
    double seconds;
    std::string output;
};

Result couple(const std::string& name, const std::vector<std::string>& extra) {
    fs::path out =
        fs::temp_directory_path() / ("mush-couple-test-" + name + "-" + std::to_string(getpid()));
    fs::remove_all(out);
    fs::create_directories(out);
    fs::path ini = out / "case.ini";
    std::ofstream(ini)
        << "[components]\ndem = " << (bin() / "peer-dem").string()
        << "\nlbm = " << (bin() / "peer-lbm").string()
        << "\n[coupling]\nsteps = 40\nn_sub = 10\ndt = 1e-4\nhydrodynamic_radius = 0.8\n"
           "timeout_s = 2\n[lattice]\nnx = 64\nny = 64\ndx = 4e-5\n"
           "[dem]\nbodies_x = 3\nbodies_y = 3\nradius = 1e-4\nspacing = 6e-4\norigin = 6e-4\n"
           "density = 2500\nthickness = 1\nvx = 1e-3\nvy = 5e-4\n"
           "[lbm]\ngamma = 1e6\n";
    std::string cmd =
        (bin() / "mush-couple").string() + " " + ini.string() + " --out=" + (out / "run").string();
    for (const auto& e : extra)
        cmd += " " + e;
    cmd += " > " + (out / "stdout.txt").string() + " 2>&1";
    auto t0 = std::chrono::steady_clock::now();
    int st = std::system(cmd.c_str());
    double dt = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::ifstream in(out / "stdout.txt");
    std::stringstream ss;
    ss << in.rdbuf();
    return {WIFEXITED(st) ? WEXITSTATUS(st) : 128, dt,
            ss.str() + "\n[run dir " + out.string() + "]"};
}

int count_segments() {
    int n = 0;
    for (auto& e : fs::directory_iterator("/dev/shm"))
        if (e.path().filename().string().rfind("mush.", 0) == 0)
            ++n;
    return n;
}
} // namespace

TEST_CASE("three processes couple through shared memory and match the closed form") {
    Result r = couple("ok", {});
    INFO(r.output);
    REQUIRE(r.status == 0);
    fs::path run =
        fs::temp_directory_path() / ("mush-couple-test-ok-" + std::to_string(getpid())) / "run";
    nlohmann::json dem = nlohmann::json::parse(std::ifstream(run / "dem" / "summary.json"));
    // Each disk: m dv/dt = -gamma A_h v, force held over n_sub substeps (explicit in the force).
    double r0 = 1e-4, m = 2500 * M_PI * r0 * r0, Ah = M_PI * 0.64 * r0 * r0, gamma = 1e6;
    double factor = 1.0 - gamma * Ah * 10 * 1e-5 / m, v = 1e-3;
    for (int k = 0; k < 40; ++k)
        v *= factor;
    // 1e-6, not round-off: measured 6.5e-8 relative since nodes sit at cell centres. Our
    // (unverified) reading: torque arms run to node centres, not to the centroids of the
    // covered areas, so disks that drift off a symmetric placement spin slightly, which the
    // closed form (pure translation) lacks. A missing or doubled node would be ~1e-2.
    CHECK(dem["momentum_x"].get<double>() == Approx(9 * m * v).epsilon(1e-6));
    nlohmann::json s = nlohmann::json::parse(std::ifstream(run / "summary.json"));
    CHECK(s["figures"]["coupling_steps"] == 40);
    CHECK(s["wall_s"].contains("exchange"));
    // No file written on the exchange path: the run directory holds only the logs and results.
    for (auto& e : fs::recursive_directory_iterator(run))
        CHECK(e.path().extension() != ".h5");
}

TEST_CASE("a crashing DEM or LBM is reported within seconds, naming the component") {
    int before = count_segments();
    for (std::string role : {"dem", "lbm"}) {
        Result r = couple("crash-" + role, {"--" + role + ".crash_at_step=7"});
        INFO(r.output);
        CHECK(r.status != 0);
        CHECK(r.seconds < 5.0);
        CHECK(r.output.find("the " + role + " component") != std::string::npos);
        CHECK(r.output.find("signal 6") != std::string::npos);
        CHECK(r.output.find("coupling step 7") != std::string::npos);
    }
    CHECK(count_segments() <= before);
}

TEST_CASE("a hung component is reported after the configured timeout") {
    for (std::string role : {"dem", "lbm"}) {
        Result r =
            couple("hang-" + role, {"--" + role + ".hang_at_step=5", "--coupling.timeout_s=1"});
        INFO(r.output);
        CHECK(r.status != 0);
        CHECK(r.seconds < 5.0);
        CHECK(r.output.find("the " + role + " component") != std::string::npos);
        CHECK(r.output.find("stopped answering") != std::string::npos);
    }
}

TEST_CASE("restart from the last consistent checkpoint ends bit for bit as an uninterrupted run") {
    Result whole = couple("whole", {"--coupling.checkpoint_every=10"});
    REQUIRE(whole.status == 0);
    // Crash the DEM at step 27: checkpoints of steps 10 and 20 exist; 20 is the last consistent.
    Result broken = couple("broken", {"--coupling.checkpoint_every=10", "--dem.crash_at_step=27"});
    REQUIRE(broken.status != 0);
    fs::path base = fs::temp_directory_path();
    fs::path run_b = base / ("mush-couple-test-broken-" + std::to_string(getpid())) / "run";
    nlohmann::json latest =
        nlohmann::json::parse(std::ifstream(run_b / "checkpoints" / "latest.json"));
    CHECK(latest["step"] == 20);
    std::string cmd = (bin() / "mush-couple").string() + " --restart " + run_b.string() +
                      " --dem.crash_at_step=-1 > " + (base / "restart.txt").string() + " 2>&1";
    int st = std::system(cmd.c_str());
    REQUIRE(WIFEXITED(st));
    REQUIRE(WEXITSTATUS(st) == 0);
    fs::path run_w = base / ("mush-couple-test-whole-" + std::to_string(getpid())) / "run";
    using mush::test::slurp;
    CHECK(slurp(run_b / "dem" / "summary.json") == slurp(run_w / "dem" / "summary.json"));
    CHECK(slurp(run_b / "coupling.dat") == slurp(run_w / "coupling.dat"));
}

TEST_CASE("a recorded run replays one component alone and reproduces its outputs") {
    fs::path rec = fs::temp_directory_path() / ("mush-couple-record-" + std::to_string(getpid()));
    fs::remove_all(rec);
    Result r = couple("record", {"--record=" + rec.string()});
    REQUIRE(r.status == 0);
    CHECK(fs::exists(rec / "000040_lbm_output.h5"));
    for (std::string role : {"lbm", "dem"}) {
        std::string out = (fs::temp_directory_path() / "replay.txt").string();
        std::string cmd = (bin() / "mush-couple").string() + " --replay " + rec.string() +
                          " --role " + role + " > " + out + " 2>&1";
        int st = std::system(cmd.c_str());
        std::string text = mush::test::slurp(out);
        INFO(text);
        REQUIRE(WIFEXITED(st));
        CHECK(WEXITSTATUS(st) == 0);
        CHECK(text.find("replayed 40 coupling steps") != std::string::npos);
        CHECK(text.find("largest relative difference: 0") != std::string::npos);
    }
}

TEST_CASE("the coupler's own options take their value after a space; a stray word is refused") {
    // `--record DIR`, as the coupler's own replay message says: DIR was read as an INI file (a
    // directory reads as an empty one) and --record took the next option as its value.
    fs::path rec =
        fs::temp_directory_path() / ("mush-couple-record-sp-" + std::to_string(getpid()));
    fs::remove_all(rec);
    Result r = couple("record_space", {"--record", rec.string(), "--coupling.steps=12"});
    INFO(r.output);
    REQUIRE(r.status == 0);
    CHECK(fs::exists(rec / "000012_lbm_output.h5"));
    CHECK(!fs::exists(rec / "000040_lbm_output.h5"));
    fs::remove_all(rec);
    // A value forgotten: the next option is not taken as it.
    r = couple("record_none", {"--record", "--coupling.steps=12"});
    CHECK(r.status != 0);
    CHECK(r.output.find("option '--record' needs a value; the next word, '--coupling.steps=12', "
                        "is an option") != std::string::npos);
    // A component's key with its value after a space leaves a word that names no INI file.
    r = couple("stray", {"--dem:sample.scale", "0.5"});
    CHECK(r.status != 0);
    CHECK(r.output.find("'0.5' is not an INI file (no such file)") != std::string::npos);
    r = couple("dir", {fs::temp_directory_path().string()});
    CHECK(r.status != 0);
    CHECK(r.output.find("is not an INI file (a directory)") != std::string::npos);
}

TEST_CASE("a component's step or lattice set on the command line is refused, naming the "
          "coupler's key") {
    // It won over the coupler's in that component alone: the DEM at another time per coupling
    // step than the liquid, or the liquid on another lattice, without a word.
    for (const auto& [arg, says] : std::vector<std::pair<std::string, std::string>>{
             {"--dem.dt=1e-5", "dem.dt is set by the coupler from coupling.dt / coupling.n_sub"},
             {"--lbm:lbm.dx=2e-5", "lbm.dx is set by the coupler from lattice.dx"},
             {"--lbm.dt=1e-4", "lbm.dt is set by the coupler from coupling.dt"}}) {
        Result r = couple("coupler_sets", {arg});
        INFO(r.output);
        CHECK(r.status != 0);
        CHECK(r.output.find(says) != std::string::npos);
    }
}

TEST_CASE("bad input to a component stops the run with the component's own message") {
    Result r = couple("badkey", {"--dem.no_such_key=3"});
    INFO(r.output);
    CHECK(r.status != 0);
    CHECK(r.seconds < 5.0);
    CHECK(r.output.find("no_such_key") != std::string::npos);
}

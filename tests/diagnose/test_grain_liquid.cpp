// The grain-liquid diagnosis on synthetic experiments whose truth is known: each fixture is made
// by `mush synth-experiment` from a truth file in workflows/experiments/grain_liquid (one
// assembly, its radiographs with detector noise; the experiment directory names no effect),
// then diagnosed by the loop with the ensemble model (3 other assemblies). The fixtures are the
// issue's small experiment: about 600 grains (member_600.ini, case C at scale 0.35), 5 d of
// plate travel in 11 frames. The member runs are
// cached in MUSH_GRAIN_LIQUID_TEST_CACHE (the environment variable, else a folder of the build;
// shared by the fixtures: the base and signature
// ensembles are the same for all; ctest runs them one at a time, RESOURCE_LOCK).
// Run one: test_diagnose_grain_liquid "[gravity]".
#include "common/error.hpp"
#include "diagnose/experiment.hpp"
#include "diagnose/loop.hpp"
#include "grain_liquid/grain_liquid_model.hpp"

#include <catch2/catch.hpp>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>

using namespace mush::diagnose;
namespace fs = std::filesystem;

namespace {

struct Outcome {
    Diagnosis d;
    std::vector<EffectSpec> effects;
    std::string first;    // the top-ranked single candidate of step 1
    nlohmann::json facts; // the model's description (what the experiment's analysis found)
};

fs::path test_cache() {
    if (const char* c = std::getenv("MUSH_GRAIN_LIQUID_TEST_CACHE"))
        return c;
    return MUSH_GRAIN_LIQUID_TEST_CACHE;
}

// `truth_seed` >= 0: the truth file's assembly replaced by that generation seed's. `member`:
// the ensemble members' workflow in workflows/experiments/grain_liquid.
Outcome diagnose_fixture(const std::string& name, const std::vector<std::string>& extra = {},
                         long truth_seed = -1, const std::string& member = "member_600.ini") {
    const fs::path src = MUSH_GRAIN_LIQUID_TRUTH_DIR;
    const fs::path cache = test_cache();
    const fs::path dir =
        cache / ("experiment_" + name +
                 (truth_seed >= 0 ? "_seed" + std::to_string(truth_seed) : std::string()));
    const std::string c = "--grain_liquid.cache=" + cache.string();
    const std::string w = "--grain_liquid.workflow=" + (src / member).string();
    std::vector<std::string> synth = {
        "--truth", (src / ("truth_" + name + ".ini")).string(), "--out", dir.string(), c, w};
    if (truth_seed >= 0)
        synth.push_back("--truth.seed=" + std::to_string(truth_seed));
    REQUIRE(grain_liquid::synth_experiment_command(synth) == 0);
    // The experiment directory declares no effect.
    REQUIRE(fs::exists(dir / "experiment.ini"));
    std::vector<std::string> overrides = {c, w};
    overrides.insert(overrides.end(), extra.begin(), extra.end());
    OpenedExperiment e = open_experiment(dir, "", overrides, default_data_dir());
    Outcome o;
    o.d = run_loop(*e.model, e.settings);
    o.effects = e.model->candidate_effects();
    o.facts = e.model->describe();
    if (!o.d.steps.empty() && !o.d.steps.front().candidates.empty())
        o.first = o.d.steps.front().candidates.front().name;
    std::printf("%s: verdict '%s', error before %.4g after %.4g, noise floor %.4g (judged: "
                "%.4g, chi2 %.4g / %d, p %.3g), first %s\n",
                name.c_str(), o.d.verdict.c_str(), o.d.base.error, o.d.final.error,
                o.d.base.noise_floor, o.d.final.noise_floor, o.d.final.chi2, o.d.final.dof,
                o.d.final_p_noise, o.first.c_str());
    for (size_t k = 0; k < o.d.final_fit.names.size(); ++k)
        std::printf("  %s = %.4g +- %.2g %s\n", o.d.final_fit.names[k].c_str(),
                    o.d.final_fit.values[k], o.d.final_fit.uncertainty[k],
                    o.d.final_fit.units[k].c_str());
    return o;
}

double fitted(const Outcome& o, const std::string& name) {
    for (size_t k = 0; k < o.d.final_fit.names.size(); ++k)
        if (o.d.final_fit.names[k] == name)
            return o.d.final_fit.values[k];
    FAIL("no fitted parameter " << name);
    return NAN;
}

void require_found(const Outcome& o, const std::string& effect, const std::string& parameter,
                   double truth) {
    CHECK(o.first == effect);
    REQUIRE(o.d.added.size() >= 1);
    CHECK(o.effects[size_t(o.d.added.front())].name == effect);
    CHECK(fitted(o, effect + "." + parameter) == Approx(truth).epsilon(0.25));
    CHECK(o.d.final.error <= 0.5 * o.d.base.error);
    // The floor the final fit is judged against: per observable the smaller of the base
    // ensemble's spread and the spread at the fitted configuration.
    CHECK(o.d.final.error <= 1.5 * o.d.final.noise_floor);
    CHECK(o.d.verdict == verdict_explained);
}

} // namespace

TEST_CASE("grain-liquid null fixture: nothing undeclared, nothing added", "[grain_liquid][null]") {
    const Outcome o = diagnose_fixture("null");
    CHECK(o.d.added.empty());
    CHECK(o.d.verdict == verdict_explained);
    CHECK(o.d.base_model_sufficient);
}

TEST_CASE("grain-liquid null fixtures on the assemblies a floor of 3 called unexplained",
          "[grain_liquid][null_seeds]") {
    // Against the spread of the 3 predicting assemblies alone these nulls read "no known
    // effect explains the residual" (error 1.66 and 2.33 x the floor, calibrated p 0.012 and
    // 0.004; 2 of 13 nulls on truth seeds 21-33, docs/diagnose.md "How many assemblies the
    // noise floor needs"). With 5 more assemblies in the floor and the noise's
    // correlation drawn: 1.024 and 1.026 x the floor, p 0.43 each, nothing added.
    for (long seed : {22L, 30L}) {
        INFO("truth seed " << seed);
        const Outcome o = diagnose_fixture("null", {}, seed);
        CHECK(o.facts.at("noise_seeds").size() == 5);
        CHECK(o.d.added.empty());
        CHECK(o.d.verdict == verdict_explained);
    }
}

TEST_CASE("grain-liquid fixture whose stage drifts, registered on fiducial markers",
          "[grain_liquid][drift]") {
    // The null's sample seen by a stage drifting 10 um right and 6 um down per frame (10 and
    // 6 px by the last of 11 frames), with two markers on the window declared: the pipeline
    // measures the drift on them and takes it out, so the loop reads the null. (With the
    // markers left out the same radiographs end "no known effect explains the residual",
    // error 1.55 x the floor: docs/diagnose.md.)
    const Outcome o = diagnose_fixture("drift");
    const auto dx = o.facts.at("experiment_drift_x_m").get<std::vector<double>>();
    const auto dy = o.facts.at("experiment_drift_y_m").get<std::vector<double>>();
    REQUIRE(dx.size() == 11);
    CHECK(dx.back() == Approx(100e-6).epsilon(0.02)); // measured 100.01 um
    CHECK(dy.back() == Approx(-60e-6).epsilon(0.02)); // measured -60.01 um
    CHECK(o.d.added.empty());
    CHECK(o.d.verdict == verdict_explained);
}

TEST_CASE("grain-liquid fixture with gravity and buoyancy", "[grain_liquid][gravity]") {
    require_found(diagnose_fixture("gravity"), "gravity_buoyancy", "g", 1.0);
}

TEST_CASE("grain-liquid fixture with an effect outside the library",
          "[grain_liquid][outside_magnification]") {
    // A magnification drift of 2% per frame (sample-detector distance): no candidate has it.
    const Outcome o = diagnose_fixture("outside_magnification");
    CHECK(o.d.verdict == verdict_unexplained);
    CHECK(o.d.final.error > 1.5 * o.d.base.noise_floor);
}

// The example of an effect outside the library: a grain-size gradient across the
// sample (diameters 0.6 to 1.4 of the mean, at the same packing). The loop must end "no known
// effect explains the residual". On the 200-grain 1 d fixtures, with the small grains on the
// left (a stiffer left side), a side wall explained part of it (0.40 of chi2) and was added;
// the chi2 it left was not noise (p = 0.003). At 600 grains and 5 d nothing is added to either
// (side_wall 0.17 and window_friction 0.07 of chi2, not significant; measured).
void require_outside_effect_not_explained(const Outcome& o) {
    for (int k : o.d.added)
        WARN("added " << o.effects[size_t(k)].name << " (partly explained)");
    CHECK(o.d.verdict == verdict_unexplained);
    CHECK_FALSE(o.d.base_model_sufficient);
}

TEST_CASE("grain-liquid fixture with a grain-size gradient (larger on the right)",
          "[grain_liquid][outside_size_gradient]") {
    require_outside_effect_not_explained(diagnose_fixture("outside_size_gradient"));
}

TEST_CASE("grain-liquid fixture with a grain-size gradient (larger on the left)",
          "[grain_liquid][outside_size_gradient_left]") {
    require_outside_effect_not_explained(diagnose_fixture("outside_size_gradient_left"));
}

TEST_CASE("grain-liquid fixture with a side wall", "[grain_liquid][side_wall]") {
    require_found(diagnose_fixture("side_wall"), "side_wall", "presence", 1.0);
}

TEST_CASE("grain-liquid fixture with Hele-Shaw wall friction", "[grain_liquid][hele_shaw]") {
    // k = 12 mu / h^2, mu = 1.7e-3 Pa s, h = 200 um.
    require_found(diagnose_fixture("hele_shaw"), "hele_shaw", "k", 12 * 1.7e-3 / (200e-6 * 200e-6));
}

TEST_CASE("grain-liquid fixture with a tilted push plate", "[grain_liquid][plate_tilt]") {
    // shear.plate_tilt = 0.18 rad: the right end of the plate meets the pack first. plate_tilt
    // is not a default candidate (it mimics a side wall): the library here is the default one
    // plus plate_tilt, side_wall included.
    require_found(
        diagnose_fixture("plate_tilt", {"--grain_liquid.candidates=gravity_buoyancy,"
                                        "side_wall,hele_shaw,window_friction,plate_tilt"}),
        "plate_tilt", "angle", 0.18);
}

// The CI's fixtures (ctest diagnose.grain_liquid.ci, always on): the same loop at 200 grains and
// 1 d, gravity and the null on one cache, two candidates (gravity_buoyancy, side_wall) to keep
// the signature runs few. Measured (session 28): gravity 3.906 -> 1.179 x the floor, g 2.09 +-
// 0.06 of 2.0, explained; the null 1.014, nothing added; both 106 s on a cold cache, 2 cores.
// The cache is keyed by the runs' input, not by the build: after a change to the model's code,
// clear build/.../tests/diagnose/grain_liquid_ci_cache (a fresh clone starts without one).
TEST_CASE("grain-liquid loop at the CI's size: gravity found, the null left alone",
          "[grain_liquid][ci]") {
    const std::vector<std::string> two = {"--grain_liquid.candidates=gravity_buoyancy,side_wall"};
    require_found(diagnose_fixture("ci_gravity", two, -1, "member.ini"), "gravity_buoyancy", "g",
                  2.0);
    const Outcome null = diagnose_fixture("ci_null", two, -1, "member.ini");
    CHECK(null.d.added.empty());
    CHECK(null.d.verdict == verdict_explained);
}

TEST_CASE("a member workflow of another sample size is refused before any ensemble runs",
          "[grain_liquid][member_size]") {
    // The null fixture's experiment (600 grains, 2.5 mm wide) with the 200-grain member
    // workflow (1.5 mm): an InputError that names both sizes, after one generate stage.
    const fs::path src = MUSH_GRAIN_LIQUID_TRUTH_DIR;
    const fs::path cache = test_cache();
    const fs::path dir = cache / "experiment_null";
    const std::string c = "--grain_liquid.cache=" + cache.string();
    REQUIRE(grain_liquid::synth_experiment_command(
                {"--truth", (src / "truth_null.ini").string(), "--out", dir.string(), c,
                 "--grain_liquid.workflow=" + (src / "member_600.ini").string()}) == 0);
    try {
        open_experiment(dir, "", {c, "--grain_liquid.workflow=" + (src / "member.ini").string()},
                        default_data_dir());
        FAIL("a 1.5 mm wide ensemble was accepted for a 2.5 mm wide experiment");
    } catch (const mush::InputError& e) {
        const std::string what = e.what();
        CHECK(what.find("another sample") != std::string::npos);
        CHECK(what.find("width") != std::string::npos);
    }
}

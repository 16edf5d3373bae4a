// The paper's four simulations end to end at a reduced scale (issue 6): each case runs through
// `mush run workflows/paper/X.ini` (generate -> coupled shear -> analyse) and the paper's
// qualitative findings are asserted from its outputs:
//  - A and B (44%, 50% solid) net contractive, C and D (66%, 71%) net dilative (Fig. 13b);
//  - the mean liquid pressure change at the end positive for A and B, negative for C and D
//    (Fig. 13c; the liquid keeps its mass as the membrane moves, docs/lbm.md);
//  - the plate stress of A and B rises without a peak, that of C and D peaks and softens
//    (Fig. 13a; where the peak lies is not asserted: at these scales it comes earlier than the
//    paper's 2 and 3 d, docs/paper-cases.md).
// The scale and plate travel are set by MUSH_PAPER_SCALE / MUSH_PAPER_TRAVEL_D (defaults below:
// scale 0.25 for A, 0.4 for B, C and D; 8 d for A and B, 5 d for C and D, sized for CI
// on 2 cores);
// docs/paper-cases.md has the scale-1 figures.
#include "test_support.hpp"

#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>

namespace fs = std::filesystem;

namespace {

double env_or(const char* name, double fallback) {
    const char* v = std::getenv(name);
    return v ? std::atof(v) : fallback;
}

struct Curve {
    std::vector<double> d, stress; // plate displacement (mean diameters), plate stress (N/m)
    double max_speed = 0;          // m/s, the fastest grain over the run
};

Curve plate_curve(const fs::path& csv) {
    std::ifstream in(csv);
    REQUIRE(in.good());
    std::string line;
    std::getline(in, line); // header
    Curve c;
    while (std::getline(in, line)) {
        std::stringstream ss(line);
        std::string cell;
        std::vector<double> row;
        while (std::getline(ss, cell, ','))
            row.push_back(std::atof(cell.c_str()));
        if (row.size() >= 5) {
            c.d.push_back(row[3]);
            c.stress.push_back(row[4]);
        }
        if (row.size() >= 8)
            c.max_speed = std::max(c.max_speed, row[7]);
    }
    return c;
}

// The mean plate stress over the last `w` diameters of travel (N/m).
double last_mean(const Curve& c, double w) {
    double sum = 0;
    size_t n = 0;
    for (size_t i = 0; i < c.d.size(); ++i)
        if (c.d[i] >= c.d.back() - w) {
            sum += c.stress[i];
            ++n;
        }
    return sum / double(n);
}

struct Outcome {
    double eps_vol_final = 0, mean_dp_final = 0; // 1, Pa (Eq. 12, Eq. 13)
    // Fig. 13a as `mush-analyze paper` judges it (summary.json plate_stress_*, from
    // components/analysis/paper/plate_softening.hpp): the maximum of the 0.5 d running mean
    // beyond the first diameter, where it lies, the last diameter's mean over it, and whether
    // the curve peaks and softens; empty when the run is too short to judge (under 2 d).
    std::optional<bool> softens;
    double peak = 0, peak_at_d = 0, last_d_over_peak = 0; // N/m, d, 1
    double final_stress = 0, travel_d = 0;                // N/m (mean over the last 0.25 d), d
    double max_grain_speed = 0; // m/s
    // Over the late half: the plate's push carried by the membrane and the liquid (fractions),
    // and the four forces' sum over the push (Newton's law: the grains' inertia only).
    double share_membrane = 0, share_liquid = 0, force_imbalance = 0;
};

// `mush run INI OPTIONS` for `travel` mean diameters of plate travel at 30 um/s, one coupling
// step of 6.66e-4 s, then the figures of its analysis.
Outcome run_workflow(const std::string& label, const std::string& ini_and_options, double travel,
                     double d_mean, double coupling_dt = 6.66e-4);

Outcome run_case(const std::string& name) {
    // B at 0.4 (about 1150 grains): at 0.25 its plate stress, after the stress-free membrane
    // installation, rose to 7.1e-5 N/m at 4.9 d and fell 26% by 8 d, contact noise on a small
    // plate; at 0.3 it is a noisy plateau from 3-4 d on whose maximum the noise places (seed 1
    // with the mass-exact moving wall: 4.80 d, the last diameter 0.87 of it, "softens"); at 0.4
    // it rises to 6.4-8.1 d on seeds 1-3 and ends at 0.91-0.94 of that (session 24,
    // docs/paper-cases.md "Reduced scale").
    // C and D at 0.4 (about 800 and 1300 grains): at 0.25 C's plate stress was contact noise
    // around a plateau and its maximum fell where the noise put it (seeds 1-3: 4.2, 4.9, 3.2 d);
    // at 0.4 both peak near 1.1-1.3 d and soften, seeds 1-3 (session 15, below).
    const double scale =
        env_or("MUSH_PAPER_SCALE", name == "B" || name == "C" || name == "D" ? 0.4 : 0.25);
    // A and B contract once the plate has compacted the loose pack ahead of it (by 8 d at this
    // scale; their start is dominated by the generated pack relaxing outward, docs/paper-cases.md);
    // C and D peak (at 1.1-1.3 d at scale 0.4) and have softened by 5 d.
    const double travel = env_or("MUSH_PAPER_TRAVEL_D", name == "A" || name == "B" ? 8.0 : 5.0);
    const double d_mean = name == "A" ? 80e-6 : name == "C" ? 130e-6 : 120e-6;
    return run_workflow(name,
                        std::string(MUSH_WORKFLOWS) + "/paper/" + name +
                            ".ini --dem:sample.scale=" + std::to_string(scale),
                        travel, d_mean);
}

Outcome run_workflow(const std::string& name, const std::string& ini_and_options, double travel,
                     double d_mean, double coupling_dt) {
    const long steps = std::lround(travel * d_mean / (30e-6 * coupling_dt));
    const fs::path out =
        fs::temp_directory_path() / ("mush-paper-" + name + "-" + std::to_string(::getpid()));
    fs::remove_all(out);
    const std::string cmd =
        (mush::test::bin_dir() / "mush").string() + " run " + ini_and_options + " --out " +
        out.string() + " --coupling.steps=" + std::to_string(steps) +
        " --dem:generate.measurement_circles=200 --coupling.checkpoint_every=0 > " +
        (out.string() + ".log") + " 2>&1";
    INFO(cmd);
    const int rc = std::system(cmd.c_str());
    INFO(mush::test::slurp(out.string() + ".log").substr(0, 4000));
    REQUIRE(rc == 0);
    Outcome o;
    const auto summary = nlohmann::json::parse(mush::test::slurp(out / "analyse" / "summary.json"));
    const auto& f = summary.at("figures");
    o.eps_vol_final = f.at("eps_vol_final").get<double>();
    o.mean_dp_final = f.at("mean_dp_final_Pa").get<double>();
    o.share_membrane = f.at("plate_force_share_membrane").get<double>();
    o.share_liquid = f.at("plate_force_share_liquid").get<double>();
    o.force_imbalance = f.at("force_imbalance_late").get<double>();
    if (f.at("plate_stress_softens").is_boolean()) {
        o.softens = f.at("plate_stress_softens").get<bool>();
        o.peak = f.at("plate_stress_running_peak").get<double>();
        o.peak_at_d = f.at("plate_stress_running_peak_at_d").get<double>();
        o.last_d_over_peak = f.at("plate_stress_last_d_over_peak").get<double>();
    }
    const Curve c = plate_curve(out / "shear" / "dem" / "timeseries.csv");
    REQUIRE(c.d.size() > 50);
    o.final_stress = last_mean(c, 0.25);
    o.travel_d = c.d.back();
    o.max_grain_speed = c.max_speed;
    std::printf("paper %s: %.1f d: eps_vol_final %+.4f, mean dp final %+.4f Pa, "
                "plate stress peak %.3e N/m at %.2f d, final %.3e N/m, last diameter's mean "
                "%.2f x the peak, fastest grain %.2e m/s; late half: membrane carries %.2f of "
                "the push, liquid %.2f, imbalance %+.3f\n",
                name.c_str(), o.travel_d, o.eps_vol_final, o.mean_dp_final, o.peak, o.peak_at_d,
                o.final_stress, o.last_d_over_peak, o.max_grain_speed, o.share_membrane,
                o.share_liquid, o.force_imbalance);
    // The forces on the grains balance: the DEM's time series and the analysis's force balance
    // add up (docs/paper-cases.md, "What holds the sample").
    CHECK(std::abs(o.force_imbalance) < 0.1);
    fs::remove_all(out);
    fs::remove(out.string() + ".log");
    return o;
}

// A peak that softens (plate_softening.hpp): the maximum of the 0.5 d running mean, beyond the
// first diameter, lies before 3/4 of the travel and the last diameter's mean stress is more than
// 10% below it. The last diameter's mean rather than the last 0.5 d window: a single late
// contact event moved that window by up to 6% (C seed 3 at scale 0.4: 0.87 of the peak over the
// last 0.25 d, 0.81 over the last 1 d).
bool peaks_then_softens(const Outcome& o) {
    REQUIRE(o.softens.has_value()); // summary.json judged the curve (travel beyond 2 d)
    return *o.softens;
}

} // namespace

TEST_CASE("paper case A (44% solid) is net contractive, its liquid pressure rises, its plate "
          "stress has no peak",
          "[A]") {
    const Outcome o = run_case("A");
    CHECK(o.eps_vol_final < 0);
    CHECK(o.mean_dp_final > 0); // Fig. 13c: the liquid pressure rises with the contraction
    CHECK_FALSE(peaks_then_softens(o));
}

TEST_CASE("paper case B (50% solid) is net contractive, its liquid pressure rises, its plate "
          "stress has no peak",
          "[B]") {
    const Outcome o = run_case("B");
    CHECK(o.eps_vol_final < 0);
    CHECK(o.mean_dp_final > 0);
    CHECK_FALSE(peaks_then_softens(o));
}

TEST_CASE("paper case C (66% solid) is net dilative with suction, its plate stress peaks and "
          "softens",
          "[C]") {
    const Outcome o = run_case("C");
    CHECK(o.eps_vol_final > 0);
    CHECK(o.mean_dp_final < 0); // Fig. 13c: suction with the dilation
    // Scale 0.4, seeds 1-3 (session 15): peaks 1.70e-4, 1.92e-4, 1.79e-4 N/m at 1.34, 1.08,
    // 1.09 d; last diameter 0.83, 0.68, 0.81 of the peak. The paper's peak is at 2 d; this
    // asserts the peak and the softening, not where the peak lies (docs/paper-cases.md).
    CHECK(peaks_then_softens(o));
}

TEST_CASE("paper case D (71% solid) is net dilative with suction, its plate stress peaks and "
          "softens",
          "[D]") {
    const Outcome o = run_case("D");
    CHECK(o.eps_vol_final > 0);
    CHECK(o.mean_dp_final < 0);
    // Scale 0.4, seeds 1-3 (session 15): peaks 2.95e-4, 3.09e-4, 2.80e-4 N/m at 1.12, 1.18,
    // 1.19 d; last diameter 0.80, 0.81, 0.84 of the peak. The paper's peak is at 3 d; at scale 1
    // this model's D rises to ~3 d and then holds a plateau (seeds 1 and 2, docs/paper-cases.md).
    CHECK(peaks_then_softens(o));
}

TEST_CASE("paper case D with the solid zone moving with its membrane: the liquid goes with the "
          "sample and no longer holds it against the plate",
          "[D_moving_rim]") {
    // coupling.solid_zone_moves (off by default, the paper's zone at rest): the rim of the solid
    // zone outside the membrane moves with the nearest membrane grain. At rest, the zone keeps the
    // liquid in place while the plate pushes the whole sample along (the membrane moves the zone
    // only by converting nodes), so the grains move up through a liquid that drifts back, and
    // a pressure gradient across the whole sample holds them: D at this scale, seed 1, the
    // liquid carries 0.35 of the push over the late half (0.57 at scale 1, the reason D holds
    // a plateau there; docs/paper-cases.md). Moving, the liquid moves with the grains
    // (1.0-1.7e-5 m/s up where at rest it drifted down at 1-3e-6 m/s), the pressure is near
    // uniform and the liquid carries 0.026 of the push; the plate stress peaks at 2.60e-4 N/m
    // at 1.08 d (at rest: 2.95e-4 at 1.12 d) and its last diameter is 0.72 of that (at rest
    // 0.80); eps_vol +0.029, mean dp -0.099 Pa (at rest +0.023, -0.050 Pa; session 16). Not
    // the default: with it A and B peak and soften too (docs/paper-cases.md).
    const Outcome o = run_workflow("D-moving-rim",
                                   std::string(MUSH_WORKFLOWS) +
                                       "/paper/D.ini --dem:sample.scale=0.4 "
                                       "--coupling.solid_zone_moves=true",
                                   5.0, 120e-6);
    CHECK(o.share_liquid < 0.1);
    CHECK(o.eps_vol_final > 0);
    CHECK(o.mean_dp_final < 0);
    CHECK(peaks_then_softens(o));
}

TEST_CASE("paper case C with the Darcy liquid swapped in follows the LBM's, also at 10 x its "
          "coupling step (issue 10)",
          "[C_darcy]") {
    // workflows/demo.ini (case C at scale 0.3) to 2 d with each liquid. Measured (session 11,
    // the calibrated generation): eps_vol +0.0179 (LBM) and +0.0141 (Darcy), mean dp -0.051 and
    // -0.118 Pa, fastest grain 5.0e-5 / 4.9e-5 m/s; a friction change of 1e-5 moves the Darcy
    // eps_vol by 1e-6 (with the previous generation, whose pack relaxed first, by 0.003).
    // Session 9, that generation: +0.0300 and +0.0280.
    // Before the wall-face fixes of docs/darcy.md the push plate kicked a grain to 8.1e-3 m/s
    // (270 x the plate's speed) at 0.31 d and the Darcy outcome swung with any perturbation.
    const std::string demo =
        std::string(MUSH_WORKFLOWS) + "/demo.ini --dem:sample.scale=0.3"; // the demo is at 0.7
    const Outcome lbm = run_workflow("C-lbm", demo, 2.0, 130e-6);
    const Outcome darcy =
        run_workflow("C-darcy", demo + " --components.lbm=mush-darcy", 2.0, 130e-6);
    CHECK(lbm.eps_vol_final > 0);
    CHECK(darcy.eps_vol_final > 0);
    CHECK(std::abs(darcy.eps_vol_final - lbm.eps_vol_final) < 0.25 * lbm.eps_vol_final);
    CHECK(lbm.mean_dp_final < 0);
    CHECK(darcy.mean_dp_final < 0);
    CHECK(darcy.max_grain_speed < 10 * 30e-6); // no kick: the plate moves at 30 um/s

    // The Darcy liquid has no inertia or sound to resolve: coupled at 10 x the LBM's step (the
    // same DEM step, 50 substeps; K_f held at the LBM lattice's 3.351 Pa, which lbm-lattice
    // storage would otherwise take from the longer step) it gives the same run. Measured
    // (session 10, the previous generation): eps_vol +0.02803 against +0.02796, mean dp -0.2697
    // against -0.2677 Pa, shear stage 5.3 s against 15.7 s (the LBM's: 12.9 s); session 11:
    // +0.0141 against +0.0141, -0.1177 against -0.1175 Pa.
    const Outcome fast = run_workflow(
        "C-darcy-10dt",
        demo + " --components.lbm=mush-darcy --coupling.dt=6.66e-3 --coupling.n_sub=50"
               " --lbm:darcy.storage=bulk-modulus --lbm:darcy.bulk_modulus=3.351",
        2.0, 130e-6, 6.66e-3);
    CHECK(fast.eps_vol_final == Approx(darcy.eps_vol_final).epsilon(0.02));
    CHECK(fast.mean_dp_final == Approx(darcy.mean_dp_final).epsilon(0.03));
    CHECK(fast.final_stress == Approx(darcy.final_stress).epsilon(0.05));
    CHECK(fast.max_grain_speed < 10 * 30e-6);
}

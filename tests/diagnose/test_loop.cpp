// The loop on a synthetic problem whose truth is known: a straight line (base model, free
// intercept and slope) plus, or not, an effect, measured with Gaussian noise of known sigma.
#include "diagnose/loop.hpp"
#include "diagnose/report.hpp"

#include <catch2/catch.hpp>
#include <gsl/gsl_cdf.h>
#include <cmath>
#include <limits>
#include <random>

using namespace mush::diagnose;

namespace {

// Observables y_i at x_i in [0, 1]; base y = a + b x. Candidates: curvature c x^2, a step
// s [x > 0.6], an oscillation o sin(6 pi x). The truth may add any of them and a narrow bump
// that is in no candidate.
struct Truth {
    double a = 1.0, b = 0.5;
    double curvature = 0, step = 0, oscillation = 0, bump = 0;
    // The scatter grows with the curvature: sigma (1 + noise_growth c), as an ensemble's spread
    // grows with an effect that makes assemblies differ more.
    double noise_growth = 0;
    // Where set, the curvature of x >= 0.5 (continuous at 0.5: each half alone is a line plus
    // its own curvature).
    double curvature_right = NAN;
};

class LineModel final : public Model {
  public:
    LineModel(const Truth& t, double sigma, unsigned seed, int n = 40,
              double curvature_upper = std::numeric_limits<double>::infinity())
        : curvature_upper_(curvature_upper), sigma_(sigma), noise_growth_(t.noise_growth) {
        std::mt19937 rng(seed);
        std::normal_distribution<double> noise(0.0, sigma * (1 + t.noise_growth * t.curvature));
        for (int i = 0; i < n; ++i) {
            const double x = (i + 0.5) / n;
            x_.push_back(x);
            const double c =
                std::isnan(t.curvature_right) || x < 0.5 ? t.curvature : t.curvature_right;
            double y = t.a + t.b * x + c * x * x + (t.curvature - c) * 0.25 + t.step * (x > 0.6) +
                       t.oscillation * std::sin(6 * M_PI * x) +
                       t.bump * std::exp(-std::pow((x - 0.3) / 0.02, 2));
            obs_.values.push_back(y + noise(rng));
            obs_.noise.push_back(sigma);
            obs_.scale.push_back(1.0);
            obs_.coordinate.push_back(x);
            obs_.group.push_back("line");
            obs_.labels.push_back("x=" + std::to_string(x));
        }
        obs_.error_metric = "RMS of measured - model";
        obs_.noise_source = "known Gaussian sigma";
    }
    std::string name() const override { return "line"; }
    const Observables& measured() const override { return obs_; }
    std::vector<ParameterSpec> base_parameters() const override {
        return {{"a", "1", 0.0, 1e-2, ""}, {"b", "1", 0.0, 1e-2, ""}};
    }
    std::vector<EffectSpec> candidate_effects() const override {
        ParameterSpec c{"c", "1", 0.0, 1e-2, ""};
        if (std::isfinite(curvature_upper_)) {
            c.upper = curvature_upper_;
            c.bound_reason = "c <= " + std::to_string(curvature_upper_);
        }
        c.lower = curvature_lower;
        return {{"curvature", "c x^2", {c}},
                {"step", "s [x > 0.6]", {{"s", "1", 0.0, 1e-2, ""}}},
                {"oscillation", "o sin(6 pi x)", {{"o", "1", 0.0, 1e-2, ""}}}};
    }
    std::vector<double> predict(const Configuration& c) const override {
        std::vector<double> y;
        for (double x : x_)
            y.push_back(c.base[0] + c.base[1] * x + c.effects[0][0] * x * x +
                        c.effects[1][0] * (x > 0.6) + c.effects[2][0] * std::sin(6 * M_PI * x));
        return y;
    }

    std::vector<double> noise_at(const Configuration& c) const override {
        std::vector<double> n(x_.size(),
                              sigma_ * (1 + noise_growth_ * std::max(0.0, c.effects[0][0])));
        // The half the fitted curvature does not follow scatters less: a fit weighted by it
        // goes there, and the noise at that fit favours the other half.
        if (std::isfinite(alternating_above))
            for (size_t i = 0; i < x_.size(); ++i)
                if ((c.effects[0][0] < alternating_above) == (x_[i] >= 0.5))
                    n[i] *= 0.2;
        return n;
    }
    std::string noise_at_source() const override { return "sigma (1 + growth c)"; }
    // A one-sided curvature (c >= 0, as gravity or a wall's presence): below its bound the
    // model is not defined.
    double curvature_lower = -std::numeric_limits<double>::infinity();
    // Where set: at a curvature below it the right half's noise is a fifth, at or above it the
    // left half's.
    double alternating_above = NAN;

  private:
    double curvature_upper_, sigma_, noise_growth_;
    std::vector<double> x_;
    Observables obs_;
};

double value_of(const FitResult& f, const std::string& name) {
    for (size_t i = 0; i < f.names.size(); ++i)
        if (f.names[i] == name)
            return f.values[i];
    return NAN;
}

} // namespace

TEST_CASE("an added effect ranks first and its magnitude is recovered", "[diagnose]") {
    for (bool refit : {true, false})
        for (unsigned seed : {7u, 8u, 9u}) {
            Truth t;
            t.curvature = 0.3;
            const LineModel m(t, 0.01, seed);
            LoopSettings s;
            s.attribution.refit = refit;
            const Diagnosis d = run_loop(m, s);
            INFO("refit attribution " << refit << ", seed " << seed);
            REQUIRE(d.steps.size() >= 1);
            CHECK(d.steps[0].candidates[0].name == "curvature");
            CHECK(d.steps[0].candidates[0].significant);
            REQUIRE(d.added.size() == 1);
            CHECK(d.added[0] == 0);
            // 3 sigma of the fitted curvature (0.021 for 40 points of sigma 0.01 with a free line)
            CHECK(value_of(d.final_fit, "curvature.c") == Approx(0.3).margin(0.065));
            CHECK(d.final_fit.uncertainty.back() == Approx(0.021).epsilon(0.2));
            CHECK(value_of(d.final_fit, "base.a") == Approx(1.0).epsilon(0.02));
            CHECK(d.verdict == verdict_explained);
            CHECK(d.final.error <= 0.5 * d.base.error);
            CHECK(d.final.error <= 1.5 * d.final.noise_floor);
        }
}

TEST_CASE("a parameter never leaves its physical range and the fit says when it sits at the bound",
          "[diagnose]") {
    // The truth's curvature (0.3) lies beyond what the candidate allows (0.1): the fit holds
    // c at 0.1 and flags it.
    Truth t;
    t.curvature = 0.3;
    const LineModel m(t, 0.01, 7, 40, 0.1);
    const Diagnosis d = run_loop(m, LoopSettings{});
    REQUIRE(d.added.size() >= 1);
    CHECK(d.added[0] == 0);
    const double c = value_of(d.final_fit, "curvature.c");
    CHECK(c <= 0.1);
    CHECK(c == Approx(0.1).margin(1e-9));
    bool flagged = false;
    for (size_t i = 0; i < d.final_fit.names.size(); ++i)
        if (d.final_fit.names[i] == "curvature.c")
            flagged = d.final_fit.bound.at(i) == "c <= 0.100000";
    CHECK(flagged);
    // c's uncertainty is that of the fit held there; the data, fitted without the bound (to 0.3
    // +- 3 sigma, test above), are left with a smaller error than with it
    const Diagnosis free = run_loop(LineModel(t, 0.01, 7), LoopSettings{});
    CHECK(d.final.error > 1.2 * free.final.error);
}

TEST_CASE("two effects are added one after the other", "[diagnose]") {
    Truth t;
    t.step = 0.08;
    t.oscillation = 0.03;
    const LineModel m(t, 0.01, 11);
    const Diagnosis d = run_loop(m, LoopSettings{});
    REQUIRE(d.added.size() == 2);
    CHECK(value_of(d.final_fit, "step.s") == Approx(0.08).epsilon(0.15));
    CHECK(value_of(d.final_fit, "oscillation.o") == Approx(0.03).epsilon(0.15));
    CHECK(d.verdict == verdict_explained);
}

TEST_CASE("the null case adds nothing", "[diagnose]") {
    for (unsigned seed : {1u, 2u, 3u}) {
        const LineModel m(Truth{}, 0.01, seed);
        const Diagnosis d = run_loop(m, LoopSettings{});
        INFO("seed " << seed);
        CHECK(d.added.empty());
        CHECK(d.verdict == verdict_explained);
        CHECK(d.base_model_sufficient);
        for (const auto& c : d.steps[0].candidates)
            CHECK_FALSE(c.significant);
        CHECK(d.final.error == Approx(d.base.error));
    }
}

TEST_CASE("a residual outside the library is not explained", "[diagnose]") {
    Truth t;
    t.bump = 0.15; // a narrow bump at x = 0.3, in no candidate
    const LineModel m(t, 0.01, 5);
    const Diagnosis d = run_loop(m, LoopSettings{});
    CHECK(d.verdict == verdict_unexplained);
    CHECK(d.final.error > 1.5 * d.final.noise_floor);
}

TEST_CASE("a small effect below the noise is not added", "[diagnose]") {
    Truth t;
    t.curvature = 0.002; // 0.2 sigma at the far end
    const LineModel m(t, 0.01, 9);
    const Diagnosis d = run_loop(m, LoopSettings{});
    CHECK(d.added.empty());
}

TEST_CASE("a residual consistent with the noise gets nothing added", "[diagnose]") {
    // 400 observables; an oscillation of 0.4 sigma is worth a chi2 of about 32, which its own
    // tests find significant, inside a total chi2 that a chi-square variable of 398 degrees of
    // freedom exceeds often: the residual as a whole is noise, so nothing is fitted to it.
    Truth t;
    t.oscillation = 0.004;
    const LineModel m(t, 0.01, 4, 400);
    LoopSettings s;
    const Diagnosis d = run_loop(m, s);
    INFO("base chi2 " << d.base.chi2 << " for " << d.base.dof << " dof");
    REQUIRE(gsl_cdf_chisq_Q(d.base.chi2, d.base.dof) >= s.explained_p);
    CHECK(d.added.empty());
    CHECK(d.verdict == verdict_explained);
    CHECK(d.stop_reason.find("consistent with the noise floor") != std::string::npos);
    // the candidate itself passes its tests, and without the stop it would be added
    REQUIRE_FALSE(d.steps.front().candidates.empty());
    CHECK(d.steps.front().candidates.front().name == "oscillation");
    CHECK(d.steps.front().candidates.front().significant);
    s.stop_at_noise = false;
    const Diagnosis d2 = run_loop(m, s);
    REQUIRE(d2.added.size() == 1);
    CHECK(d2.steps.front().added_name == "oscillation");
}

TEST_CASE("an effect that leaves a residual above the noise does not explain it, even within "
          "1.5 x the floor",
          "[diagnose]") {
    // The curvature is real; a narrow bump in no candidate is left after it. Its RMS stays under
    // 1.5 x the floor, but its chi2 is one noise reaches with p < 0.01: "explained" would claim
    // more than the data allow (the grain-size gradient put down to a side wall, docs/diagnose.md).
    // Measured: error 0.0215 -> 0.0134 against a floor of 0.01, chi2 72.1 for 37 dof, p 5e-4.
    Truth t;
    t.curvature = 0.3;
    t.bump = 0.08;
    const LineModel m(t, 0.01, 5);
    LoopSettings s;
    const Diagnosis d = run_loop(m, s);
    INFO("error " << d.base.error << " -> " << d.final.error << ", chi2 " << d.final.chi2
                  << " for " << d.final.dof << " dof, p " << d.final_p_noise);
    REQUIRE(d.added.size() == 1);
    CHECK(d.steps.front().added_name == "curvature");
    REQUIRE(d.final.error <= s.explained_factor * d.final.noise_floor);
    CHECK(d.final_p_noise < s.explained_p);
    CHECK(d.verdict == verdict_unexplained);
    CHECK(d.partly_explained);
    // With the error factor alone (the rule before session 10) the same fit was "explained".
    s.explained_p = 0;
    CHECK(run_loop(m, s).verdict == verdict_explained);
}

TEST_CASE("the final fit is refitted against the noise at its own configuration and judged "
          "against the smaller noise",
          "[diagnose]") {
    // growth -0.5: the curvature (0.3) shrinks the scatter to 0.85 x the base model's, and the
    // data are one draw at the truth: judged at that noise the right fit is noise.
    Truth t;
    t.curvature = 0.3;
    t.noise_growth = -0.5;
    const LineModel shrinking(t, 0.01, 11);
    const Diagnosis d = run_loop(shrinking, LoopSettings{});
    INFO("error " << d.base.error << " -> " << d.final.error << ", floor "
                  << d.final_at_base_noise.noise_floor << " (base) " << d.final.noise_floor
                  << " (judged), chi2 " << d.final_at_base_noise.chi2 << " / " << d.final.chi2);
    REQUIRE(d.added.size() == 1);
    CHECK(d.steps.front().added_name == "curvature");
    CHECK(value_of(d.final_fit, "curvature.c") == Approx(0.3).margin(0.065));
    CHECK(d.final.noise_floor == Approx(0.85 * d.base.noise_floor).epsilon(0.05));
    CHECK(d.final_at_base_noise.noise_floor == Approx(d.base.noise_floor));
    CHECK(d.final_p_noise >= 0.01);
    CHECK(d.verdict == verdict_explained);
    // The error keeps its metric: the same whichever noise it is judged against.
    CHECK(d.final.error == Approx(d.final_at_base_noise.error));

    // growth 5: the curvature makes the scatter 2.5 x the base's. An effect whose model
    // scatters more cannot make a residual look like noise: judged at the base noise the
    // residual's chi2/dof is ~6, "no known effect explains the residual" (partly explained).
    t.noise_growth = 5;
    const LineModel growing(t, 0.01, 11);
    const Diagnosis g = run_loop(growing, LoopSettings{});
    INFO("growing: chi2 " << g.final.chi2 << " / " << g.final.dof);
    REQUIRE(g.added.size() >= 1);
    CHECK(g.steps.front().added_name == "curvature");
    CHECK(g.final.noise_floor == Approx(g.base.noise_floor));
    CHECK(g.final.reduced_chi2() > 3);
    CHECK(g.verdict == verdict_unexplained);
    CHECK(g.partly_explained);
    CHECK(d.noise_refit_settled);
    CHECK(g.noise_refit_settled);
}

TEST_CASE("a refit against the noise at its configuration that does not settle is reported",
          "[diagnose]") {
    // The left half's curvature is 0.2, the right half's 0.4 (one curvature over both fits
    // 0.477, over the left half weighted 0.431, over the right 0.492), and the noise at a
    // fitted curvature below 0.46 is a fifth on the right, at or above it on the left: each
    // pass's fit goes to the half the noise favours, and the noise there favours the other
    // (0.477 -> 0.431 -> 0.492 -> 0.431). (The
    // false side wall on the null of truth seed 38 with the noise guard off did this:
    // docs/diagnose.md, session 28.)
    Truth t;
    t.curvature = 0.2;
    t.curvature_right = 0.4;
    LineModel m(t, 0.002, 5);
    m.alternating_above = 0.46;
    const Diagnosis d = run_loop(m, LoopSettings{});
    INFO("added " << d.added.size() << ", stop: " << d.stop_reason);
    REQUIRE_FALSE(d.added.empty());
    CHECK(d.steps.front().added_name == "curvature");
    CHECK_FALSE(d.noise_refit_settled);
    CHECK(summary_json(m, d, LoopSettings{}).at("noise_refit_settled") == false);
    // The right half's noise a fifth at any curvature: the first pass moves (0.477 -> 0.492)
    // and the noise there is the one it was weighted by, so another pass would not move.
    m.alternating_above = 10;
    const Diagnosis once = run_loop(m, LoopSettings{});
    REQUIRE_FALSE(once.added.empty());
    CHECK(value_of(once.final_fit, "curvature.c") ==
          Approx(value_of(d.steps.front().fit, "curvature.c") + 0.015).margin(0.01));
    CHECK(once.noise_refit_settled);
}

// The noise test when the noise floor is itself an estimate: an experiment that is one more
// draw of the same assemblies, a model that is the mean of 3 members and a noise from the
// members' spread pooled as the grain-liquid model pools it (a 4-row and a 1-row pool of
// profile means, five 7-row pools of deviations). The chi-square test that takes that noise as
// exact rejects far more often than its level; chi2_calibrated rejects at its level.
TEST_CASE("with a noise floor estimated from 3 members the noise test keeps its level",
          "[diagnose]") {
    const int members = 3;
    const std::vector<int> pool_rows = {4, 1, 7, 7, 7, 7, 7};
    std::mt19937 rng(20261223);
    std::normal_distribution<double> draw(0.0, 1.0);
    const int trials = 4000;
    const double level = 0.01;
    int rejected_exact = 0, rejected_calibrated = 0;
    for (int t = 0; t < trials; ++t) {
        Observables m;
        std::vector<double> prediction;
        for (size_t p = 0; p < pool_rows.size(); ++p) {
            std::vector<double> means;
            double ss = 0;
            for (int i = 0; i < pool_rows[p]; ++i) {
                std::vector<double> x(members);
                double mean = 0;
                for (double& v : x)
                    mean += (v = draw(rng)) / members;
                for (double v : x)
                    ss += (v - mean) * (v - mean);
                means.push_back(mean);
            }
            const double dof = double((members - 1) * pool_rows[p]);
            const double sigma = std::sqrt(ss / dof) * std::sqrt(1 + 1.0 / members);
            for (double mean : means) {
                m.values.push_back(draw(rng));
                prediction.push_back(mean);
                m.noise.push_back(sigma);
                m.scale.push_back(sigma);
                m.noise_pool.push_back(int(p));
                m.noise_dof.push_back(dof);
            }
        }
        const ResidualSummary r = summarize_residual(m, prediction, 0);
        rejected_exact += gsl_cdf_chisq_Q(r.chi2, r.dof) < level;
        rejected_calibrated += r.p_noise < level;
        // Never more than the chi2 itself: estimated noise makes large values likelier.
        REQUIRE(r.chi2_calibrated <= r.chi2 + 1e-9);
    }
    const double exact = double(rejected_exact) / trials;
    const double calibrated = double(rejected_calibrated) / trials;
    INFO("rejected at p < 0.01: taking the noise as exact " << exact << ", calibrated "
                                                             << calibrated);
    CHECK(exact > 0.1);
    // 4000 trials: one binomial standard deviation at 1% is 0.0016.
    CHECK(calibrated > 0.005);
    CHECK(calibrated < 0.016);
}

TEST_CASE("with the noise known the calibrated chi2 is the chi2", "[diagnose]") {
    Observables m;
    m.values = {1.0, -2.0, 0.5};
    m.noise = {1.0, 2.0, 0.5};
    m.scale = m.noise;
    const ResidualSummary r = summarize_residual(m, {0.0, 0.0, 0.0}, 1);
    CHECK(r.chi2 == Approx(3.0));
    CHECK(r.chi2_calibrated == Approx(3.0));
    CHECK(r.p_noise == Approx(gsl_cdf_chisq_Q(3.0, 2)));
}

TEST_CASE("a one-sided effect whose signature fits with the wrong sign explains nothing",
          "[diagnose]") {
    // The truth curves down (c = -0.3); the curvature candidate allows c >= 0 only. Its
    // unbounded projection explained most of chi2 with c = -0.3 and was called significant;
    // the loop then refitted it from there, the fit sat at c = 0 and the loop stopped without
    // trying anything else.
    for (bool refit : {false, true}) {
        Truth t;
        t.curvature = -0.3;
        LineModel m(t, 0.01, 7);
        m.curvature_lower = 0.0;
        LoopSettings s;
        s.attribution.refit = refit;
        const Diagnosis d = run_loop(m, s);
        INFO("refit attribution " << refit);
        REQUIRE_FALSE(d.steps.empty());
        for (const auto& a : d.steps.front().candidates)
            if (a.name == "curvature") {
                CHECK_FALSE(a.significant);
                CHECK(a.explained_fraction == Approx(0.0).margin(1e-9));
                REQUIRE(a.amplitudes.size() == 1);
                CHECK(a.amplitudes[0] >= 0.0);
            }
        for (int k : d.added)
            CHECK(k != 0);
    }
}

TEST_CASE("a fit started beyond a bound moves back inside to the optimum", "[diagnose]") {
    Truth t;
    t.curvature = 0.6;
    const LineModel m(t, 0.01, 7, 40, 1.0); // c <= 1
    Configuration start = m.base_configuration();
    start.effects[0][0] = 2.0; // a linearised amplitude past the bound
    const FitResult f = fit_model(m, start, {0});
    CHECK(value_of(f, "curvature.c") == Approx(0.6).margin(0.065));
    CHECK(f.bound.back().empty());
}

TEST_CASE("the noise guard and the verdict agree: a residual called noise is explained",
          "[diagnose]") {
    // 400 observables and an oscillation of 0.6 sigma (worth a chi2 of about 72, which its own
    // tests find significant): the base chi2 (398 dof) falls on either side of explained_p
    // (0.01) and often between alpha (1e-3) and it, where the guard had stopped with
    // "consistent with the noise floor" and the verdict then said "no known effect explains
    // the residual". Now the guard is the verdict's test: there the oscillation is added.
    int guarded = 0, window = 0;
    for (unsigned seed = 1; seed <= 24; ++seed) {
        Truth t;
        t.oscillation = 0.006;
        const LineModel m(t, 0.01, seed, 400);
        LoopSettings s;
        const Diagnosis d = run_loop(m, s);
        const double p = gsl_cdf_chisq_Q(d.base.chi2, d.base.dof);
        INFO("seed " << seed << ", base p " << p << ", " << d.stop_reason);
        if (d.stop_reason.find("consistent with the noise floor") != std::string::npos) {
            ++guarded;
            CHECK(p >= s.explained_p);
            CHECK(d.verdict == verdict_explained);
            CHECK(d.added.empty());
        }
        if (p >= s.attribution.alpha && p < s.explained_p) {
            ++window;
            REQUIRE(d.added.size() == 1);
            CHECK(d.steps.front().added_name == "oscillation");
            CHECK(d.verdict == verdict_explained);
        }
    }
    CHECK(guarded > 0);
    CHECK(window > 0);
}

TEST_CASE("a candidate that a refit cannot test is not refitted: too few observables",
          "[diagnose]") {
    // 4 observables: the base line (2) with a pair of candidates (2) leaves no degree of
    // freedom; the refit attribution threw for it (fit_model: 4 observables cannot fit 4).
    Truth t;
    t.curvature = 0.3;
    const LineModel m(t, 0.01, 7, 4);
    LoopSettings s;
    s.attribution.refit = true;
    s.attribution.max_combination = 2;
    Diagnosis d;
    REQUIRE_NOTHROW(d = run_loop(m, s));
    for (const auto& step : d.steps)
        for (const auto& a : step.candidates)
            if (a.effects.size() == 2)
                CHECK_FALSE(a.significant);
}

namespace {

// The grain-liquid model's shape on pure noise: an ensemble mean of 3 members against one
// more draw, per observable; its noise estimated per pool from the members' spread as that
// model pools it (grain_liquid_model.cpp, noise_of), x sqrt(1 + 1/N): five means of their own
// (2 degrees of freedom each) and a 2-row and four 8-row profiles of deviations from their own
// mean (centred: 2 (n - 1) degrees of freedom). One base parameter
// (an offset of the means, as the base friction moves every profile) and three candidates with
// fixed signatures that load on every observable (centred in the profiles).
class EnsembleNoiseModel final : public Model {
  public:
    static constexpr int members = 3;
    static std::vector<int> pool_rows() { return {1, 1, 1, 1, 1, 2, 8, 8, 8, 8}; }
    static bool centred(size_t pool) { return pool_rows()[pool] > 1; }

    EnsembleNoiseModel(std::mt19937& rng, const std::vector<std::vector<double>>& signatures)
        : signatures_(signatures) {
        std::normal_distribution<double> draw(0.0, 1.0);
        const auto rows = pool_rows();
        for (size_t p = 0; p < rows.size(); ++p) {
            const int n = rows[p];
            // rows x (experiment, members...), each centred over the rows where the pool is.
            std::vector<std::vector<double>> x(size_t(n), std::vector<double>(members + 1));
            for (auto& row : x)
                for (double& v : row)
                    v = draw(rng);
            if (centred(p))
                for (int c = 0; c <= members; ++c) {
                    double mean = 0;
                    for (const auto& row : x)
                        mean += row[size_t(c)] / n;
                    for (auto& row : x)
                        row[size_t(c)] -= mean;
                }
            double ss = 0;
            std::vector<double> means;
            for (const auto& row : x) {
                double mean = 0;
                for (int c = 1; c <= members; ++c)
                    mean += row[size_t(c)] / members;
                for (int c = 1; c <= members; ++c)
                    ss += (row[size_t(c)] - mean) * (row[size_t(c)] - mean);
                means.push_back(mean);
            }
            // As the grain-liquid model pools it: the mean of the rows' variances (a
            // deviation's own spread where the pool is centred), of (N - 1) (n - 1) degrees of
            // freedom there.
            const double dof = double((members - 1) * (centred(p) ? n - 1 : n));
            const double sigma = std::sqrt(ss / ((members - 1) * n)) * std::sqrt(1 + 1.0 / members);
            for (int i = 0; i < n; ++i) {
                obs_.values.push_back(x[size_t(i)][0]);
                mean_.push_back(means[size_t(i)]);
                obs_.noise.push_back(sigma);
                obs_.scale.push_back(sigma);
                obs_.noise_pool.push_back(int(p));
                obs_.noise_dof.push_back(dof);
                obs_.noise_centred.push_back(centred(p));
                obs_.coordinate.push_back(double(obs_.size()));
                obs_.group.push_back("pool " + std::to_string(p));
                obs_.labels.push_back("row " + std::to_string(obs_.size()));
                offset_.push_back(centred(p) ? 0.0 : 1.0);
            }
        }
        obs_.error_metric = "RMS of (measured - model) / noise";
        obs_.noise_source = "3-member spread";
    }
    // Signatures centred where the pools are.
    static std::vector<std::vector<double>> draw_signatures(std::mt19937& rng, int count) {
        std::normal_distribution<double> draw(0.0, 1.0);
        std::vector<std::vector<double>> out;
        const auto rows = pool_rows();
        for (int k = 0; k < count; ++k) {
            std::vector<double> s;
            for (size_t p = 0; p < rows.size(); ++p) {
                std::vector<double> v(size_t(rows[p]));
                double mean = 0;
                for (double& x : v)
                    mean += (x = draw(rng)) / rows[p];
                for (double x : v)
                    s.push_back(centred(p) ? x - mean : x);
            }
            out.push_back(s);
        }
        return out;
    }
    std::string name() const override { return "ensemble noise"; }
    const Observables& measured() const override { return obs_; }
    std::vector<ParameterSpec> base_parameters() const override {
        return {{"offset", "1", 0.0, 1e-2, ""}};
    }
    std::vector<EffectSpec> candidate_effects() const override {
        std::vector<EffectSpec> e;
        for (size_t k = 0; k < signatures_.size(); ++k)
            e.push_back({"signature_" + std::to_string(k), "a s_k", {{"a", "1", 0.0, 1e-2, ""}}});
        return e;
    }
    std::vector<double> predict(const Configuration& c) const override {
        std::vector<double> y = mean_;
        for (size_t i = 0; i < y.size(); ++i) {
            y[i] += c.base[0] * offset_[i];
            for (size_t k = 0; k < signatures_.size(); ++k)
                y[i] += c.effects[k][0] * signatures_[k][i];
        }
        return y;
    }

  private:
    std::vector<std::vector<double>> signatures_;
    std::vector<double> mean_, offset_;
    Observables obs_;
};

} // namespace

TEST_CASE("with a noise floor estimated from 3 members a candidate fitted to noise keeps the "
          "tests' level",
          "[diagnose]") {
    // Taken as exact, the 3-member floor makes a pool whose spread came out small weigh far too
    // much, and a candidate that loads on it explains a large share of the chi2: on a null
    // experiment (truth seed 22) a side wall was added that way (docs/diagnose.md). The tests
    // now draw their statistics' distributions from the estimate's uncertainty (drop_test.hpp).
    std::mt19937 rng(20261225);
    const auto signatures = EnsembleNoiseModel::draw_signatures(rng, 3);
    AttributionSettings s;
    s.alpha = 0.01;
    s.max_combination = 1;
    s.null_draws = 2000; // p resolves 5e-4, alpha is 0.01
    const int trials = 1500;
    int significant_exact = 0, significant_tested = 0;
    for (int t = 0; t < trials; ++t) {
        const EnsembleNoiseModel model(rng, signatures);
        const FitResult base = fit_model(model, model.base_configuration(), {});
        const auto cands = attribute(model, base, {}, s);
        bool any_exact = false, any_tested = false;
        for (const auto& a : cands) {
            // The tests as they were, the noise taken as exact.
            const int dof_after = int(model.measured().size()) - 1 - a.parameters;
            const double F =
                (a.delta_chi2 / a.parameters) / ((base.chi2 - a.delta_chi2) / dof_after);
            any_exact = any_exact || (gsl_cdf_chisq_Q(a.delta_chi2, a.parameters) < s.alpha &&
                                      gsl_cdf_fdist_Q(F, a.parameters, dof_after) < s.alpha &&
                                      a.explained_fraction >= s.min_explained_fraction);
            any_tested = any_tested || a.significant;
        }
        significant_exact += any_exact;
        significant_tested += any_tested;
    }
    const double exact = double(significant_exact) / trials;
    const double tested = double(significant_tested) / trials;
    INFO("a candidate significant at alpha 0.01 (3 candidates): noise taken as exact "
         << exact << ", calibrated " << tested);
    CHECK(exact > 0.08);
    // At most the 3 candidates' alpha each (one binomial standard deviation at 3%: 0.0044).
    CHECK(tested < 0.035);
}

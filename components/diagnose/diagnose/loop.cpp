#include "diagnose/loop.hpp"

#include "diagnose/drop_test.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <gsl/gsl_cdf.h>

namespace mush::diagnose {
namespace {

std::string fmt(const char* f, double v) {
    char b[64];
    std::snprintf(b, sizeof b, f, v);
    return b;
}

void say(Log* log, const std::string& s) {
    if (log)
        log->line(s);
}

} // namespace

Diagnosis run_loop(const Model& model, const LoopSettings& s, Log* log) {
    Diagnosis d;
    const Observables& m = model.measured();
    d.base_fit = fit_model(model, model.base_configuration(), {});
    d.base = summarize_residual(m, d.base_fit.prediction, int(d.base_fit.values.size()));
    // Where the noise floor is estimated, the verdict's p is drawn as the candidates' tests
    // draw theirs (drop_test.hpp: with the noise's correlation where declared, which the
    // calibrated chi2 leaves out): the share of pure-noise draws whose chi2 after the fit's
    // free parameters is at least the observed one.
    const DropTests drop_tests(m, s.attribution.null_draws);
    const auto draw_p = [&](ResidualSummary& r, const FitResult& f) {
        if (drop_tests.drawn() && r.dof > 0)
            r.p_noise = drop_tests.p_residual(f.weighted_jacobian, r.chi2);
    };
    draw_p(d.base, d.base_fit);
    say(log, "base fit: error " + fmt("%.4g", d.base.error) + ", noise floor " +
                 fmt("%.4g", d.base.noise_floor) + ", chi2/dof " +
                 fmt("%.4g", d.base.reduced_chi2()));

    FitResult current = d.base_fit;
    ResidualSummary res = d.base;
    const int n_candidates = int(model.candidate_effects().size());
    while (true) {
        LoopStep step;
        if (int(d.added.size()) >= s.max_effects || int(d.added.size()) >= n_candidates) {
            d.stop_reason = "reached the limit of " + std::to_string(s.max_effects) + " effects";
            d.steps.push_back(std::move(step));
            break;
        }
        step.candidates = attribute(model, current, d.added, s.attribution, &drop_tests);
        std::vector<const Attribution*> significant;
        for (const auto& a : step.candidates)
            if (a.effects.size() == 1 && a.significant)
                significant.push_back(&a);
        for (const auto& a : step.candidates)
            if (a.effects.size() == 1)
                say(log,
                    "  candidate " + a.name + ": explains " + fmt("%.3f", a.explained_fraction) +
                        ", p_noise " + fmt("%.3g", a.p_value) + ", p_lack_of_fit " +
                        fmt("%.3g", a.p_lack_of_fit) + (a.significant ? " (significant)" : ""));
        if (significant.empty()) {
            d.stop_reason = "no remaining candidate is significant";
            d.steps.push_back(std::move(step));
            break;
        }
        // The candidates are scored and reported either way; a residual that is itself
        // consistent with the noise has nothing to explain, and an effect fitted to it would be
        // fitted to noise (a null fixture at 2 d added a side wall and a window friction to a
        // chi2 of 56.7 for 41 degrees of freedom, p = 0.05).
        // This guard reads "noise" strictly, with the noise floor taken as exact: a residual
        // that only the calibrated test (chi2_calibrated, the verdict's) calls noise may still
        // hold an effect that a candidate's own tests find. A plate tilt of 0.18 rad (error
        // 1.36 x a 3-member floor, calibrated p 0.13) is one: plate_tilt explained 0.65 of
        // chi2 at p 4e-12 (lack of fit 3e-10), and the calibrated guard added nothing.
        // It is the verdict's own test (error within explained_factor of the floor, p of at
        // least explained_p) on that strict chi2, and on the verdict's own p where that is
        // drawn (a Monte-Carlo p need not stay above the exact one), so a residual it calls
        // noise is one the verdict calls explained. At alpha it
        // had stopped on residuals the verdict then called unexplained (p between alpha and
        // explained_p): "consistent with the noise floor" and "no known effect explains the
        // residual" in one report.
        const double p_noise = res.dof > 0 ? std::min(gsl_cdf_chisq_Q(res.chi2, res.dof),
                                                      drop_tests.drawn() ? res.p_noise : 1.0)
                                           : 0.0;
        if (s.stop_at_noise && p_noise >= s.explained_p &&
            res.error <= s.explained_factor * res.noise_floor) {
            d.stop_reason =
                "the residual is consistent with the noise floor (chi2 " + fmt("%.4g", res.chi2) +
                " for " + std::to_string(res.dof) +
                " degrees of freedom, p = " + fmt("%.3g", p_noise) +
                (drop_tests.drawn() ? ", the smaller of the chi-square law's with the noise taken "
                                      "as exact and the drawn one"
                                    : " with the noise taken as exact") +
                "): nothing is added";
            d.steps.push_back(std::move(step));
            break;
        }
        // Switch on the best significant candidate from its linearised amplitude and refit
        // every free parameter; when its refit does not lower chi2 significantly (a nonlinear
        // effect whose linear score overstated it), the next significant one is tried.
        const Attribution* best = nullptr;
        FitResult refit;
        std::vector<int> active;
        std::string refused;
        for (const Attribution* cand : significant) {
            Configuration start = current.config;
            for (size_t j = 0; j < cand->amplitudes.size(); ++j)
                start.effects[cand->effects[0]][j] = cand->amplitudes[j];
            std::vector<int> on = d.added;
            on.push_back(cand->effects[0]);
            FitResult f = cand->refitted ? cand->fit : fit_model(model, start, on);
            // Tested as the attribution tests it, at the candidate's design (drop_test.hpp).
            const double drop = current.chi2 - f.chi2;
            const double p_drop =
                drop > 0 ? drop_tests(cand->design, cand->parameters, drop, f.chi2).p_noise : 1.0;
            if (p_drop < s.attribution.alpha) {
                best = cand;
                refit = std::move(f);
                active = std::move(on);
                step.refit_delta_chi2 = drop;
                step.refit_p_value = p_drop;
                break;
            }
            say(log, "  the refit with " + cand->name + " lowers chi2 by " + fmt("%.4g", drop) +
                         " (p " + fmt("%.3g", p_drop) + "): not significant, not added");
            refused += (refused.empty() ? "" : ", ") + cand->name;
            if (cand == significant.front()) {
                step.refit_delta_chi2 = drop;
                step.refit_p_value = p_drop;
            }
        }
        if (!best) {
            d.stop_reason = "the refit with " + refused + " does not lower chi2 significantly";
            d.steps.push_back(std::move(step));
            break;
        }
        step.added = best->effects[0];
        step.added_name = best->name;
        step.fit = refit;
        step.residual = summarize_residual(m, refit.prediction, int(refit.values.size()));
        draw_p(step.residual, refit);
        say(log, "added " + best->name + ": error " + fmt("%.4g", step.residual.error) +
                     ", chi2/dof " + fmt("%.4g", step.residual.reduced_chi2()));
        d.added = active;
        current = refit;
        res = step.residual;
        d.steps.push_back(std::move(step));
    }
    d.final_fit = current;
    d.final_at_base_noise = res;
    d.final = res;
    // The fit and its verdict against the noise at the fitted configuration (Model::noise_at):
    // an effect can change the scatter (a buoyant pack's ensemble spreads half as much as one
    // at rest). The fit is reweighted by the noise there and refitted until it moves less than
    // half its uncertainty (at most 3 times: each new configuration may cost an ensemble of the
    // real model).
    if (!d.added.empty()) {
        // Per observable the smaller of the base noise and the noise at the configuration:
        // the fit is weighted by the noise its verdict is judged against. (Weighted by the
        // noise at the configuration alone, a side wall on truth seed 22, whose ensemble
        // scatters more in some profiles, was refitted away from those profiles, from an error
        // of 1.16 to 1.65, and then judged at the base noise there.)
        const auto smaller_noise = [&](std::vector<double> n) {
            for (size_t i = 0; i < n.size() && i < m.size(); ++i)
                n[i] = std::min(n[i], m.noise[i]);
            return n;
        };
        // `used`: the noise the current fit was weighted by. The final fit is judged against
        // that same noise, also when the third pass still moved (then the noise at its new
        // configuration, which no fit was weighted by, is not asked for: an ensemble saved).
        Observables used = m, at = m;
        at.noise = smaller_noise(model.noise_at(current.config));
        for (int pass = 0; pass < 3 && at.noise.size() == m.size() && at.noise != used.noise;
             ++pass) {
            const FitResult refit = fit_model(model, current.config, d.added, &at);
            bool moved = false;
            for (size_t j = 0; j < refit.values.size(); ++j)
                moved = moved || std::abs(refit.values[j] - current.values[j]) >
                                     0.5 * refit.uncertainty[j];
            say(log, "refit against the noise at the fitted configuration (pass " +
                         std::to_string(pass + 1) + "): chi2 " + fmt("%.4g", refit.chi2) +
                         (moved ? ", moved" : ", settled"));
            current = refit;
            used = at;
            d.noise_refit_settled = !moved;
            if (!moved || pass == 2)
                break;
            at.noise = smaller_noise(model.noise_at(current.config));
            // the same noise as the pass just made: another pass would refit the same weights
            if (at.noise == used.noise)
                d.noise_refit_settled = true;
        }
        d.final_fit = current;
        if (!d.noise_refit_settled)
            say(log, "the refit against the noise at the fitted configuration did not settle in "
                     "3 passes: the last pass's fit is kept");
        // Judged against the same smaller noise: an effect whose ensemble scatters more cannot
        // make a residual look like noise (with 3 members a side wall's ensemble on one
        // assembly put the floor at 8.4 x the base's and read "explained" for an error that had
        // not halved).
        d.final = summarize_residual(used, current.prediction, int(current.values.size()));
        draw_p(d.final, current);
        d.final_at_base_noise = summarize_residual(m, current.prediction, int(current.values.size()));
        if (d.final.noise_floor != d.final_at_base_noise.noise_floor)
            say(log, "final fit against the noise at its configuration: floor " +
                         fmt("%.4g", d.final.noise_floor) + " (base " +
                         fmt("%.4g", d.final_at_base_noise.noise_floor) + "), chi2/dof " +
                         fmt("%.4g", d.final.reduced_chi2()) + " (" +
                         fmt("%.4g", d.final_at_base_noise.reduced_chi2()) +
                         " against the base noise)");
    }
    d.final_p_noise = d.final.dof > 0 ? d.final.p_noise : 1.0;
    const bool at_floor = d.final.error <= s.explained_factor * d.final.noise_floor &&
                          d.final_p_noise >= s.explained_p;
    // Two verdicts, as summary.json promises; a base model already at the floor is "explained"
    // with nothing added (`base_model_sufficient` says so).
    d.verdict = at_floor ? verdict_explained : verdict_unexplained;
    d.base_model_sufficient = d.added.empty() && at_floor;
    d.partly_explained = !d.added.empty() && !at_floor;
    say(log, "verdict: " + d.verdict + " (" + d.stop_reason + ")");
    return d;
}

} // namespace mush::diagnose

#include "diagnose/report.hpp"

#include "common/plot.hpp"

#include <cmath>
#include <cstdio>
#include <set>
#include <sstream>

namespace mush::diagnose {
namespace {

std::string num(double v, const char* f = "%.5g") {
    char b[64];
    std::snprintf(b, sizeof b, f, v);
    return b;
}

nlohmann::json candidate_json(const Attribution& a) {
    return {{"name", a.name},
            {"explained_fraction", a.explained_fraction},
            {"significant", a.significant},
            {"delta_chi2", a.delta_chi2},
            {"p_value", a.p_value},
            {"p_lack_of_fit", a.p_lack_of_fit},
            {"parameters", a.parameters}};
}

// One field of the free parameters of `fit` that belong to effect `name` ("name.param"), keyed
// by the parameter's name; `field(i)` gives it for parameter i, null leaves the key out.
template <class Field>
nlohmann::json effect_field(const FitResult& fit, const std::string& name, Field field) {
    nlohmann::json j = nlohmann::json::object();
    const std::string prefix = name + ".";
    for (size_t i = 0; i < fit.names.size(); ++i)
        if (fit.names[i].rfind(prefix, 0) == 0) {
            nlohmann::json v = field(i);
            if (!v.is_null())
                j[fit.names[i].substr(prefix.size())] = std::move(v);
        }
    return j;
}

nlohmann::json parameter_table(const FitResult& fit) {
    nlohmann::json j = nlohmann::json::array();
    for (size_t i = 0; i < fit.names.size(); ++i) {
        nlohmann::json p = {{"name", fit.names[i]},
                            {"value", fit.values[i]},
                            {"uncertainty", fit.uncertainty[i]},
                            {"unit", fit.units[i]}};
        if (!fit.bound[i].empty())
            p["at_bound"] = fit.bound[i];
        j.push_back(std::move(p));
    }
    return j;
}

std::string md_parameters(const FitResult& fit) {
    std::ostringstream o;
    o << "| parameter | value | uncertainty (1 sigma) | unit |\n|---|---|---|---|\n";
    for (size_t i = 0; i < fit.names.size(); ++i) {
        const bool bound = !fit.bound[i].empty();
        o << "| " << fit.names[i] << " | " << num(fit.values[i], "%.6g")
          << (bound ? " (at its bound: " + fit.bound[i] + ")" : "") << " | "
          << num(fit.uncertainty[i], "%.3g") << " | " << fit.units[i] << " |\n";
    }
    return o.str();
}

std::string md_candidates(const std::vector<Attribution>& cs) {
    std::ostringstream o;
    o << "| candidate | parameters | explained fraction | delta chi2 | p (noise floor) | p (lack "
         "of "
         "fit) | significant |\n|---|---|---|---|---|---|---|\n";
    for (const auto& a : cs)
        o << "| " << a.name << " | " << a.parameters << " | " << num(a.explained_fraction, "%.4f")
          << " | " << num(a.delta_chi2, "%.4g") << " | " << num(a.p_value, "%.3g") << " | "
          << num(a.p_lack_of_fit, "%.3g") << " | " << (a.significant ? "yes" : "no") << " |\n";
    return o.str();
}

void write_plots(RunDirectory& rd, const Model& model, const Diagnosis& d) {
    const Observables& m = model.measured();
    std::vector<std::string> groups;
    for (const auto& g : m.group)
        if (std::find(groups.begin(), groups.end(), g) == groups.end())
            groups.push_back(g);
    // One block per group (gnuplot `index`), blank-line separated.
    std::ostringstream dat;
    dat << "# coordinate[" << m.coordinate_unit << "] measured[" << m.unit << "] noise[" << m.unit
        << "] base_model final_model rel_residual_base rel_residual_final"
        << " rel_noise  (rel = / scale)\n";
    for (const auto& g : groups) {
        dat << "# group " << g << "\n";
        for (size_t i = 0; i < m.size(); ++i)
            if (m.group[i] == g)
                dat << num(m.coordinate[i], "%.8g") << ' ' << num(m.values[i], "%.8g") << ' '
                    << num(m.noise[i], "%.4g") << ' ' << num(d.base_fit.prediction[i], "%.8g")
                    << ' ' << num(d.final_fit.prediction[i], "%.8g") << ' '
                    << num(d.base.residual[i] / m.scale[i], "%.6g") << ' '
                    << num(d.final.residual[i] / m.scale[i], "%.6g") << ' '
                    << num(m.noise[i] / m.scale[i], "%.4g") << '\n';
        dat << "\n\n";
    }
    rd.write_text("observables.dat", dat.str());
    const std::string xl = m.coordinate_name + " [" + m.coordinate_unit + "]";
    std::ostringstream gp;
    gp << gnuplot_preamble("observables") << "set xlabel '" << xl << "'\nset ylabel 'observable ["
       << m.unit << "]'\nset key top left\nplot ";
    for (size_t g = 0; g < groups.size(); ++g) {
        gp << (g ? ", \\\n  " : "") << "'observables.dat' index " << g
           << " u 1:2:3 w yerrorbars pt 7 lc " << g + 1 << " t 'measured " << groups[g] << "', "
           << "'' index " << g << " u 1:4 w l dt 2 lc " << g + 1 << " t 'base model', "
           << "'' index " << g << " u 1:5 w l lw 2 lc " << g + 1 << " t 'final model'";
    }
    gp << "\n";
    draw_plot(rd.path(), "observables", gp.str());
    std::ostringstream gr;
    gr << gnuplot_preamble("residual") << "set xlabel '" << xl
       << "'\nset ylabel '(measured - model) / scale'\nset key outside bottom center horizontal\n"
       << "plot ";
    for (size_t g = 0; g < groups.size(); ++g) {
        gr << (g ? ", \\\n  " : "") << "'observables.dat' index " << g
           << " u 1:6 w lp pt 6 dt 2 lc " << g + 1 << " t 'base " << groups[g] << "', "
           << "'' index " << g << " u 1:7 w lp pt 7 lc " << g + 1 << " t 'final " << groups[g]
           << "', '' index " << g << " u 1:8 w l lc 'grey' notitle, '' index " << g
           << " u 1:(-$8) w l lc 'grey' " << (g ? "notitle" : "t 'noise floor (1 sigma)'");
    }
    gr << "\n";
    draw_plot(rd.path(), "residual", gr.str());

    // Explained fractions of the single candidates, one block per loop step.
    std::ostringstream cd;
    cd << "# step candidate explained_fraction significant(1/0)\n";
    for (size_t k = 0; k < d.steps.size(); ++k)
        for (const auto& a : d.steps[k].candidates)
            if (a.effects.size() == 1)
                cd << k << " \"" << a.name << "\" " << num(a.explained_fraction, "%.6f") << ' '
                   << (a.significant ? 1 : 0) << '\n';
    rd.write_text("candidates.dat", cd.str());
    std::ostringstream gc;
    gc << gnuplot_preamble("candidates")
       << "set style data histograms\nset style fill solid 0.8 border -1\nset yrange [0:1]\n"
          "set ylabel 'explained fraction of chi2 (step 0: base residual)'\n"
          "set xtics rotate by -30\nplot 'candidates.dat' u ($1==0?$3:1/0):xtic(2) t 'step 0'\n";
    draw_plot(rd.path(), "candidates", gc.str());
}

} // namespace

nlohmann::json summary_json(const Model& model, const Diagnosis& d, const LoopSettings& s) {
    nlohmann::json j;
    j["model"] = model.name();
    j["verdict"] = d.verdict;
    j["partly_explained"] = d.partly_explained;
    j["noise_refit_settled"] = d.noise_refit_settled;
    j["final_p_noise"] = d.final_p_noise;
    j["base_model_sufficient"] = d.base_model_sufficient;
    j["error_after_over_noise_floor"] =
        d.final.noise_floor > 0 ? d.final.error / d.final.noise_floor : 0.0;
    j["stop_reason"] = d.stop_reason;
    j["error_metric"] = model.measured().error_metric;
    j["noise_source"] = model.measured().noise_source;
    j["error_before"] = d.base.error;
    j["error_after"] = d.final.error;
    j["noise_floor"] = d.base.noise_floor;
    // The verdict's floor: per observable the smaller of the base noise and the noise at the
    // final configuration (Model::noise_at; the same as noise_floor for a model whose noise
    // does not depend on it).
    j["noise_floor_final"] = d.final.noise_floor;
    j["noise_source_final"] = model.noise_at_source().empty() ? model.measured().noise_source
                                                              : model.noise_at_source();
    j["chi2_after_at_base_noise"] = d.final_at_base_noise.chi2;
    j["error_ratio"] = d.base.error > 0 ? d.final.error / d.base.error : 0.0;
    j["chi2_before"] = d.base.chi2;
    j["chi2_after"] = d.final.chi2;
    // The chi2 the verdict's noise test uses: with the estimated noise floor's own uncertainty.
    j["chi2_calibrated_before"] = d.base.chi2_calibrated;
    j["chi2_calibrated_after"] = d.final.chi2_calibrated;
    j["p_noise_before"] = d.base.dof > 0 ? d.base.p_noise : 0.0;
    j["dof_before"] = d.base.dof;
    j["dof_after"] = d.final.dof;
    j["candidates"] = nlohmann::json::array();
    j["combinations"] = nlohmann::json::array();
    if (!d.steps.empty())
        for (const auto& a : d.steps.front().candidates)
            j[a.effects.size() == 1 ? "candidates" : "combinations"].push_back(candidate_json(a));
    j["added"] = nlohmann::json::array();
    for (int k : d.added) {
        const std::string name = model.candidate_effects()[k].name;
        const FitResult& f = d.final_fit;
        nlohmann::json added = {
            {"name", name},
            {"parameters", effect_field(f, name, [&](size_t i) { return f.values[i]; })},
            {"uncertainty", effect_field(f, name, [&](size_t i) { return f.uncertainty[i]; })}};
        const nlohmann::json bound = effect_field(f, name, [&](size_t i) {
            return f.bound[i].empty() ? nlohmann::json() : nlohmann::json(f.bound[i]);
        });
        if (!bound.empty())
            added["at_bound"] = bound;
        j["added"].push_back(std::move(added));
    }
    j["base_parameters"] = parameter_table(d.base_fit);
    j["final_parameters"] = parameter_table(d.final_fit);
    j["steps"] = nlohmann::json::array();
    for (const auto& st : d.steps) {
        nlohmann::json sj;
        sj["candidates"] = nlohmann::json::array();
        for (const auto& a : st.candidates)
            sj["candidates"].push_back(candidate_json(a));
        sj["added"] = st.added_name;
        if (st.added >= 0) {
            sj["refit_delta_chi2"] = st.refit_delta_chi2;
            sj["refit_p_value"] = st.refit_p_value;
            sj["error_after"] = st.residual.error;
            sj["chi2_after"] = st.residual.chi2;
            sj["parameters"] = parameter_table(st.fit);
        }
        j["steps"].push_back(sj);
    }
    j["settings"] = {{"alpha", s.attribution.alpha},
                     {"min_explained_fraction", s.attribution.min_explained_fraction},
                     {"max_combination", s.attribution.max_combination},
                     {"attribution", s.attribution.refit ? "refit" : "linear"},
                     {"max_effects", s.max_effects},
                     {"explained_factor", s.explained_factor},
                     {"explained_p", s.explained_p}};
    j["model_details"] = model.describe();
    return j;
}

void write_report(RunDirectory& rd, const Model& model, const Diagnosis& d, const LoopSettings& s,
                  const nlohmann::json& config, const nlohmann::json& wall_s) {
    nlohmann::json j = summary_json(model, d, s);
    j["program"] = "mush diagnose";
    j["config"] = config;
    j["wall_s"] = wall_s;
    rd.write_json("summary.json", j);
    write_plots(rd, model, d);
    model.write_artifacts(rd.path(), d.base_fit.config, d.final_fit.config);

    const Observables& m = model.measured();
    std::ostringstream o;
    o << "# Diagnosis: " << model.name() << "\n\n";
    o << "**Verdict: " << d.verdict << "** (" << d.stop_reason << ").";
    if (d.partly_explained)
        o << " Partly explained: the added effects lower the error from " << num(d.base.error)
          << " to " << num(d.final.error) << "; what remains is "
          << num(d.final.error / d.final.noise_floor, "%.3g") << " x the noise floor (chi2 "
          << num(d.final.chi2) << " for " << d.final.dof << " degrees of freedom; "
          << num(d.final.chi2_calibrated) << " with the noise's own uncertainty, p = "
          << num(d.final_p_noise, "%.3g") << ") and no candidate explains it.";
    if (!d.noise_refit_settled)
        o << " The refit against the noise at the fitted configuration still moved on its "
             "third pass (the fit and the noise it is weighted by do not agree): the figures "
             "after are its last pass's.";
    o << "\n\n";
    o << "| | error | noise floor | chi2 / dof | chi2 calibrated (p) |\n|---|---|---|---|---|\n";
    auto calibrated = [&](const ResidualSummary& r) {
        return num(r.chi2_calibrated) + " (" + num(r.dof > 0 ? r.p_noise : 0.0, "%.3g") + ")";
    };
    o << "| base model | " << num(d.base.error) << " | " << num(d.base.noise_floor) << " | "
      << num(d.base.chi2) << " / " << d.base.dof << " | " << calibrated(d.base) << " |\n";
    for (const auto& st : d.steps)
        if (st.added >= 0)
            o << "| + " << st.added_name << " | " << num(st.residual.error) << " | "
              << num(st.residual.noise_floor) << " | " << num(st.residual.chi2) << " / "
              << st.residual.dof << " | " << calibrated(st.residual) << " |\n";
    o << "\nError metric: " << m.error_metric << ". Error after / before: "
      << num(d.base.error > 0 ? d.final.error / d.base.error : 0, "%.4f") << ".\n\n";
    o << "Noise floor: " << m.noise_source << "\n\n";
    const bool drawn = noise_is_estimated(m) && s.attribution.null_draws > 0;
    if (!m.noise_dof.empty())
        o << "The noise floor is itself estimated (per pool of observables from a few degrees "
             "of freedom), so the verdict's test against it uses chi2 calibrated: per pool its "
             "F statistic mapped to the chi-square value of the same tail probability (the "
             "guard that adds nothing to a residual that is noise takes the noise as exact, "
             "the strict reading).";
    if (drawn)
        o << " Its p (the table's) is drawn as the candidates' tests below draw theirs: the "
             "share of the draws whose chi2 after the fit's free parameters is at least the "
             "observed one"
          << (m.noise_covariance.empty()
                  ? ""
                  : ", the draws correlated as the model estimated its noise to be (a pool's "
                    "rows are not independent, and the prediction shares assemblies with the "
                    "floor)")
          << ".";
    if (drawn)
        o << " The candidates' two tests take their statistics' distributions from "
          << s.attribution.null_draws << " draws of pure noise weighted by such an estimate ("
          << (m.noise_covariance.empty()
                  ? "per pool a standard normal vector, less its mean where the pool's rows are "
                    "deviations from it, over sqrt(u), u a chi-square of the pool's degrees of "
                    "freedom over them"
                  : "a vector of noise correlated as the model's estimate says, each pool's "
                    "rows over the root mean square of as many more such vectors as its "
                    "estimate pooled, less the part it shares with them")
          << "), fitted at each candidate's design: a p-value is (1 + the draws at or beyond "
             "the statistic) / (1 + the draws).";
    if (!m.noise_dof.empty())
        o << "\n\n";
    if (d.final.noise_floor != d.final_at_base_noise.noise_floor)
        o << "The final fit is refitted against the noise at its own configuration ("
          << model.noise_at_source() << ") and judged against the smaller of that and the "
          << "base noise, per observable: floor " << num(d.final.noise_floor)
          << ", chi2 " << num(d.final.chi2) << " / " << d.final.dof << " (against the base "
          << "noise: floor " << num(d.final_at_base_noise.noise_floor) << ", chi2 "
          << num(d.final_at_base_noise.chi2) << ").\n\n";
    o << "Tests: a candidate is significant when switching it on lowers chi2 (noise-floor "
         "weighted) by more than "
      << (drawn ? "the draws of pure noise above lower it by "
                : "a chi-square variable with as many degrees of freedom k as its parameters "
                  "exceeds ")
      << "with probability alpha = " << num(s.attribution.alpha, "%.3g")
      << " (test against the noise floor), when F = (delta chi2 / k) / (chi2 after / dof after) "
         "also has p < alpha"
      << (drawn ? " among the draws' F" : "")
      << " (test against the residual that is left, which no candidate may explain), and it "
         "explains at least "
      << num(s.attribution.min_explained_fraction, "%.3g") << " of chi2"
      << ". Explained fraction = drop of chi2 / chi2 before, "
      << (s.attribution.refit
              ? "from a nonlinear refit of every free parameter with the candidate switched on "
                "(model runs, started from its linearised amplitude and from off). "
              : "from the linear fit of the residual onto the candidate's signature together "
                "with the parameters already free. ")
      << "Uncertainties are 1 sigma from the fit covariance, scaled by chi2/dof when that exceeds "
         "1. Verdict \"explained\" needs the error after within "
      << num(s.explained_factor, "%.3g")
      << " x the noise floor and its chi2 one that noise reaches with p >= "
      << num(s.explained_p, "%.3g") << " (here p = " << num(d.final_p_noise, "%.3g") << ").\n\n";
    o << "## Base fit\n\n" << md_parameters(d.base_fit) << "\n";
    for (size_t k = 0; k < d.steps.size(); ++k) {
        const auto& st = d.steps[k];
        o << "## Step " << k + 1 << "\n\nCandidates on the residual of the model so far:\n\n"
          << md_candidates(st.candidates) << "\n";
        if (st.added >= 0)
            o << "Added **" << st.added_name << "**; refit lowers chi2 by "
              << num(st.refit_delta_chi2) << " (p = " << num(st.refit_p_value, "%.3g")
              << "), error " << num(st.residual.error) << ".\n\n"
              << md_parameters(st.fit) << "\n";
        else
            o << "Nothing added: " << d.stop_reason << ".\n\n";
    }
    o << "## Observables\n\n| observable | measured | noise | base model | final model |\n"
         "|---|---|---|---|---|\n";
    for (size_t i = 0; i < m.size(); ++i)
        o << "| " << m.labels[i] << " | " << num(m.values[i], "%.6g") << " | "
          << num(m.noise[i], "%.3g") << " | " << num(d.base_fit.prediction[i], "%.6g") << " | "
          << num(d.final_fit.prediction[i], "%.6g") << " |\n";
    const std::string extra = model.report_section();
    if (!extra.empty())
        o << "\n" << extra << "\n";
    o << "\nPlots: observables.png, residual.png, candidates.png (data: observables.dat, "
         "candidates.dat; scripts: *.gp).\n";
    rd.write_text("report.md", o.str());
}

} // namespace mush::diagnose

// diagnose.stepwedge: the loop on the real neutron radiographs of two water step wedges
// (workflows/experiments/stepwedge, data in ../shared/data/stepwedge). Must show: after the
// effects the loop adds, the RMS relative residual of -ln T is at most half the base model's,
// and mu of the 20 s and 60 s data sets agree within 2%.
#include "common/validation.hpp"
#include "diagnose/experiment.hpp"
#include "diagnose/loop.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>

namespace mush::diagnose {

mush::validation::Case stepwedge_case() {
    return {"diagnose.stepwedge",
            "measured-data loop on the step-wedge radiographs: residual halved, mu(20 s) = "
            "mu(60 s) within 2%",
            [] {
                using mush::validation::Metric;
                std::filesystem::path dir = MUSH_WORKFLOWS_EXPERIMENTS_DIR;
                if (const char* s = std::getenv("MUSH_SOURCE_DIR"))
                    dir = std::filesystem::path(s) / "workflows" / "experiments";
                OpenedExperiment e = open_experiment(dir / "stepwedge", {}, {}, default_data_dir());
                const Diagnosis d = run_loop(*e.model, e.settings);
                auto value = [&](const FitResult& f, const std::string& name) {
                    for (size_t i = 0; i < f.names.size(); ++i)
                        if (f.names[i] == name)
                            return f.values[i];
                    return std::nan("");
                };
                const double mu20 = value(d.final_fit, "base.mu_20s");
                const double mu60 = value(d.final_fit, "base.mu_60s");
                const double b20 = value(d.base_fit, "base.mu_20s");
                const double b60 = value(d.base_fit, "base.mu_60s");
                mush::validation::CaseResult r;
                r.metrics.push_back(Metric::at_most("residual ratio after/before",
                                                    d.final.error / d.base.error, 0.5));
                r.metrics.push_back(
                    Metric::within("mu(20 s) / mu(60 s) - 1", mu20 / mu60 - 1, 0.0, 0.02));
                // The open beam's own black-body background (bb_open_beam, reported, not in the
                // model): more matter in the beam scatters more, so it lies between zero and the
                // empty wedges' background.
                const nlohmann::json facts = e.model->describe(); // kept: the loop reads it
                for (const auto& sj : facts.at("sets")) {
                    const double ratio = sj.at("background_open_open_beam").get<double>() /
                                         sj.at("background_open_reference").get<double>();
                    const std::string set = sj.at("name").get<std::string>();
                    r.metrics.push_back(
                        Metric::at_least("open-beam / empty-wedge background, " + set, ratio, 0.0));
                    r.metrics.push_back(
                        Metric::at_most("open-beam / empty-wedge background, " + set, ratio, 1.0));
                }
                char b[512];
                std::snprintf(b, sizeof b,
                              "base: error %.4f (noise floor %.4f), mu 20s %.2f 1/m, 60s %.2f 1/m;"
                              " after: error %.4f, mu 20s %.2f 1/m, 60s %.2f 1/m",
                              d.base.error, d.base.noise_floor, b20, b60, d.final.error, mu20,
                              mu60);
                r.notes.push_back(b);
                std::string added;
                for (const auto& st : d.steps)
                    if (st.added >= 0)
                        added += (added.empty() ? "" : ", ") + st.added_name;
                r.notes.push_back("added: " + (added.empty() ? std::string("nothing") : added) +
                                  "; verdict: " + d.verdict);
                return r;
            }};
}

} // namespace mush::diagnose

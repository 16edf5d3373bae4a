// `mush diagnose`: the command line of the loop (the driver's cmd_diagnose.cpp calls this).
#include "common/error.hpp"
#include "common/run_directory.hpp"
#include "diagnose/experiment.hpp"
#include "diagnose/report.hpp"

#include <cstdio>
#include <iostream>

namespace mush::diagnose {

namespace {
const char* usage =
    "Usage: mush diagnose --experiment DIR [--model FILE.ini] --out DIR [--data_dir DIR]\n"
    "                     [--section.key=value ...]\n"
    "Fits the experiment's base model, attributes the residual to the candidate effects of the\n"
    "model, adds the significant ones and writes report.md, summary.json and plots to --out.\n"
    "DIR/experiment.ini names the kind of experiment (kinds: ";

std::filesystem::path data_root(const std::string& given) {
    return given.empty() ? default_data_dir() : std::filesystem::path(given);
}
} // namespace

int diagnose_command(const std::vector<std::string>& args) {
    std::string experiment, model, out, data_dir;
    std::vector<std::string> overrides;
    bool help = false;
    for (size_t i = 0; i < args.size(); ++i) {
        const std::string& a = args[i];
        auto value = [&](const std::string& key, std::string& into) {
            if (a == "--" + key) {
                if (i + 1 >= args.size())
                    throw InputError("--" + key + " needs a value");
                into = args[++i];
                return true;
            }
            if (a.rfind("--" + key + "=", 0) == 0) {
                into = a.substr(key.size() + 3);
                return true;
            }
            return false;
        };
        if (a == "--help" || a == "-h")
            help = true;
        else if (value("experiment", experiment) || value("model", model) || value("out", out) ||
                 value("data_dir", data_dir))
            continue;
        else if (a.rfind("--", 0) == 0) {
            overrides.push_back(a);
            if (a.find('=') == std::string::npos && i + 1 < args.size())
                overrides.push_back(args[++i]);
        } else
            throw InputError("diagnose: unexpected argument '" + a + "' (INI files go to --model)");
    }
    if (help || experiment.empty()) {
        std::string kinds;
        for (const auto& k : experiment_kinds())
            kinds += (kinds.empty() ? "" : ", ") + k.name;
        std::fputs((std::string(usage) + kinds + ").\n").c_str(), help ? stdout : stderr);
        if (help && !experiment.empty()) {
            // Every key of this experiment's kind, with units and defaults.
            auto e = open_experiment(experiment, model, overrides, data_root(data_dir),
                                     /*build_model=*/false);
            std::cout << e.effective_ini;
        }
        return help ? 0 : 2;
    }
    if (out.empty())
        throw InputError("diagnose: --out DIR is required");
    const double t0 = wall_seconds();
    // The experiment is read before the run directory exists: bad input leaves nothing behind.
    OpenedExperiment e = open_experiment(experiment, model, overrides, data_root(data_dir));
    const double t_load = wall_seconds() - t0;
    RunDirectory rd(out, /*echo_log=*/true);
    rd.log().line("mush diagnose --experiment " + experiment +
                  (model.empty() ? "" : " --model " + model));
    rd.log().line("model: " + e.model->name() + ", " + std::to_string(e.model->measured().size()) +
                  " observables, " + std::to_string(e.model->candidate_effects().size()) +
                  " candidate effects");
    const Diagnosis d = run_loop(*e.model, e.settings, &rd.log());
    const double t_loop = wall_seconds() - t0 - t_load;
    rd.write_text("diagnose.ini", e.effective_ini);
    write_report(rd, *e.model, d, e.settings, e.config,
                 {{"load", t_load}, {"loop", t_loop}, {"total", wall_seconds() - t0}});
    std::printf("verdict: %s\nerror before %.4g, after %.4g, noise floor %.4g (%s)\nreport: %s\n",
                d.verdict.c_str(), d.base.error, d.final.error, d.base.noise_floor,
                e.model->measured().error_metric.c_str(), (rd.path() / "report.md").c_str());
    return 0;
}

} // namespace mush::diagnose

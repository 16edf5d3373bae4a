#include "calibration.hpp"

#include "calibration_search.hpp"
#include "child_process.hpp"
#include "commands.hpp"
#include "common/error.hpp"
#include "common/h5io.hpp"
#include "common/options.hpp"
#include "common/plot.hpp"
#include "common/progress.hpp"
#include "common/run_directory.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <limits>
#include <nlohmann/json.hpp>
#include <sstream>

namespace fs = std::filesystem;

namespace mush::driver {

namespace {

Options calibration_options() {
    Options o("mush run (kind = calibration)",
              "finds, for each listed workflow, the value of one of its options that brings one "
              "figure of its summary to a target (Brent's method, each evaluation a run)");
    o.text("calibration.workflows", "",
           "the workflows to calibrate, comma-separated (found beside this file, in the current "
           "folder or among the shipped workflows)")
        .text("calibration.targets", "",
              "the figure's target for each workflow, comma-separated, in calibration.figure_unit")
        .text("calibration.parameter", "",
              "the option each evaluation sets, as on mush run's command line without the "
              "dashes (e.g. dem:generate.friction)")
        .text("calibration.parameter_unit", "1", "the parameter's SI unit (for the outputs)")
        .real("calibration.lower", 0, "parameter_unit", "lower end of the search")
        .real("calibration.upper", 1, "parameter_unit", "upper end of the search")
        .text("calibration.figure", "generate:packing_fraction_measurement_circles",
              "STAGE:KEY, the figure KEY of STAGE/summary.json of an evaluation's run")
        .text("calibration.figure_unit", "1", "the figure's SI unit (for the outputs)")
        .real("calibration.tolerance", 0.003, "figure_unit",
              "accepted |figure - target| (no tighter than the figure's own noise)", 0,
              std::numeric_limits<double>::infinity(), true)
        .real("calibration.parameter_tolerance", 1e-3, "parameter_unit",
              "the search stops when its bracket is narrower (the figure jumps across the "
              "target)",
              0, std::numeric_limits<double>::infinity(), true)
        .integer("calibration.max_evaluations", 10, "1",
                 "runs per workflow at most, the two ends included", 2, 100)
        .text("calibration.stages", "generate",
              "the stages each evaluation runs (comma-separated; the figure's stage among them)")
        .text("calibration.overrides", "",
              "options every evaluation gets, space-separated (e.g. --dem:sample.scale=0.5)");
    return o;
}

std::string trim(const std::string& s) {
    const auto b = s.find_first_not_of(" \t\r\n");
    if (b == std::string::npos)
        return "";
    return s.substr(b, s.find_last_not_of(" \t\r\n") - b + 1);
}

std::vector<std::string> split(const std::string& s, char sep) {
    std::vector<std::string> out;
    std::stringstream in(s);
    std::string item;
    while (std::getline(in, item, sep))
        if (!trim(item).empty())
            out.push_back(trim(item));
    return out;
}

std::string number(double v) {
    char b[40];
    std::snprintf(b, sizeof b, "%.9g", v);
    return b;
}

struct Case {
    std::string name;  // the workflow's stem (made unique)
    fs::path workflow; // as resolved
    double target = 0;
    CalibrationSearch search;
    std::vector<std::string> dirs; // each evaluation's run folder, in order
    std::vector<double> wall_s;
    std::vector<CalibrationEvaluation> made; // as they finished (kept when a later run fails)
    std::string failure; // a run that failed, if one did
};

fs::path resolve_workflow(const std::string& entry, const WorkflowFile& wf) {
    const fs::path beside = fs::path(wf.path).parent_path() / entry;
    if (fs::exists(beside))
        return beside;
    if (fs::exists(entry))
        return entry;
    const fs::path shipped = fs::path(workflows_dir()) / entry;
    if (fs::exists(shipped))
        return shipped;
    throw InputError("file '" + wf.path + "': calibration.workflows: '" + entry +
                     "' is not found (looked beside the file, in the current folder and in " +
                     workflows_dir() + ")");
}

// The figure KEY of DIR/STAGE/summary.json.
double read_figure(const fs::path& run, const std::string& stage, const std::string& key) {
    const fs::path file = run / stage / "summary.json";
    if (!fs::exists(file))
        throw InputError("calibration.figure: " + file.string() + " is missing (is '" + stage +
                         "' among calibration.stages?)");
    const nlohmann::json j = read_json_file(file);
    const nlohmann::json figures = j.value("figures", nlohmann::json::object());
    if (!figures.contains(key) || !figures[key].is_number()) {
        std::string known;
        for (const auto& [k, v] : figures.items())
            if (v.is_number())
                known += (known.empty() ? "" : ", ") + k;
        throw InputError("calibration.figure: '" + key + "' is not a number in " + file.string() +
                         " (its figures: " + known + ")");
    }
    return figures[key].get<double>();
}

struct Settings {
    std::string parameter, parameter_unit, stage, key, figure_unit, stages;
    double lower = 0, upper = 1, tolerance = 0, parameter_tolerance = 0;
    int max_evaluations = 10;
    std::vector<std::string> overrides;
};

void write_outputs(RunDirectory& rd, const WorkflowFile& wf, const Settings& s,
                   const std::vector<Case>& cases, double wall) {
    // The evaluations as a table gnuplot reads by block (one per workflow).
    std::ostringstream dat;
    std::ostringstream plot;
    plot << gnuplot_preamble("calibration") << "set termoption noenhanced\nset xlabel '"
         << s.parameter << " [" << s.parameter_unit << "]'\nset ylabel '" << s.key << " ["
         << s.figure_unit << "]'\nset key outside right\nplot ";
    for (size_t c = 0; c < cases.size(); ++c) {
        const Case& k = cases[c];
        dat << (c ? "\n\n" : "") << "# " << k.name << " (" << k.workflow.string() << "), target "
            << number(k.target) << "\n# evaluation  " << s.parameter << " [" << s.parameter_unit
            << "]  " << s.key << " [" << s.figure_unit << "]\n";
        for (size_t e = 0; e < k.search.evaluations.size(); ++e)
            dat << e << " " << number(k.search.evaluations[e].x) << " "
                << number(k.search.evaluations[e].figure) << "\n";
        plot << (c ? ", \\\n     " : "") << "'calibration.dat' index " << c
             << " using 2:3 with points pt 7 lc " << c + 1 << " title '" << k.name << "', "
             << number(k.target) << " with lines dt 2 lc " << c + 1 << " title '" << k.name
             << " target'";
    }
    plot << "\n";
    rd.write_text("calibration.dat", dat.str());
    std::string why;
    if (!draw_plot(rd.path(), "calibration", plot.str(), &why))
        rd.log().line("plot calibration.png not drawn: " + why);

    {
        AtomicFile af(rd.file("calibration.h5"));
        h5::Handle f = h5::create_file(af.temp_path());
        for (const Case& k : cases) {
            h5::Handle g = h5::open_or_create_group(f.id(), k.name);
            std::vector<double> x, y;
            for (const auto& e : k.search.evaluations) {
                x.push_back(e.x);
                y.push_back(e.figure);
            }
            h5::write(g.id(), "parameter", x, {x.size()}, s.parameter_unit);
            h5::write(g.id(), "figure", y, {y.size()}, s.figure_unit);
            h5::attr(g.id(), "workflow", k.workflow.string());
            h5::attr(g.id(), "parameter_name", s.parameter);
            h5::attr(g.id(), "figure_name", s.stage + ":" + s.key);
            h5::attr(g.id(), "target", k.target);
            h5::attr(g.id(), "status", k.failure.empty() ? k.search.status : "run failed");
        }
        h5::close_written(f, af.final_path());
        af.commit();
    }

    nlohmann::json j;
    j["program"] = "mush run (calibration)";
    j["workflow"] = fs::absolute(wf.path).string();
    j["parameter"] = {
        {"name", s.parameter}, {"unit", s.parameter_unit}, {"lower", s.lower}, {"upper", s.upper}};
    j["figure"] = {
        {"name", s.stage + ":" + s.key}, {"unit", s.figure_unit}, {"tolerance", s.tolerance}};
    j["cases"] = nlohmann::json::array();
    std::ostringstream commands;
    for (const Case& k : cases) {
        nlohmann::json c;
        c["name"] = k.name;
        c["workflow"] = k.workflow.string();
        c["target"] = k.target;
        c["status"] = k.failure.empty() ? k.search.status : "run failed";
        if (!k.failure.empty())
            c["failure"] = k.failure;
        c["evaluations"] = nlohmann::json::array();
        for (size_t e = 0; e < k.search.evaluations.size(); ++e)
            c["evaluations"].push_back({{"parameter", k.search.evaluations[e].x},
                                        {"figure", k.search.evaluations[e].figure},
                                        {"run", k.dirs[e]},
                                        {"wall_s", k.wall_s[e]}});
        if (!k.search.evaluations.empty()) {
            c["value"] = k.search.x;
            c["achieved"] = k.search.figure;
            c["residual"] = k.search.figure - k.target;
            c["bracket"] = {k.search.bracket_lower, k.search.bracket_upper};
            j["figures"][k.name + ".value"] = k.search.x;
            j["figures"][k.name + ".achieved"] = k.search.figure;
        }
        j["figures"][k.name + ".converged"] = k.search.converged() && k.failure.empty();
        j["cases"].push_back(c);
        if (k.search.converged() && k.failure.empty()) {
            commands << "mush run " << k.workflow.string() << " --" << s.parameter << "="
                     << number(k.search.x);
            for (const auto& o : s.overrides)
                commands << " " << o;
            commands << "   # " << s.key << " " << number(k.search.figure) << ", target "
                     << number(k.target) << "\n";
        } else {
            commands << "# " << k.name << ": "
                     << (k.failure.empty() ? k.search.status : "run failed")
                     << " (calibration.dat)\n";
        }
    }
    j["wall_s"] = wall;
    rd.write_json("summary.json", j);
    rd.write_text("calibrated.txt", commands.str());
}

} // namespace

int run_calibration(const WorkflowFile& wf, const std::string& out,
                    const std::vector<std::string>& pass, bool force) {
    Options o = calibration_options();
    for (const auto& a : pass)
        if (a == "--help" || a == "-h") {
            std::cout << o.help();
            return 0;
        }
    const std::string source = "file '" + wf.path + "'";
    o.parse_text(wf.body, source);
    o.parse_args(pass);

    Settings s;
    s.parameter = trim(o.get_text("calibration.parameter"));
    s.parameter_unit = o.get_text("calibration.parameter_unit");
    s.figure_unit = o.get_text("calibration.figure_unit");
    s.lower = o.get_real("calibration.lower");
    s.upper = o.get_real("calibration.upper");
    s.tolerance = o.get_real("calibration.tolerance");
    s.parameter_tolerance = o.get_real("calibration.parameter_tolerance");
    s.max_evaluations = int(o.get_integer("calibration.max_evaluations"));
    s.stages = o.get_text("calibration.stages");
    if (s.parameter.empty() || s.parameter.rfind("--", 0) == 0 ||
        s.parameter.find_first_of("= \t") != std::string::npos)
        throw InputError(source + ": calibration.parameter = '" + s.parameter +
                         "' must name one option without dashes or value, e.g. "
                         "dem:generate.friction");
    if (!(s.lower < s.upper))
        throw InputError(source + ": calibration.lower = " + number(s.lower) +
                         " must be below calibration.upper = " + number(s.upper));
    const std::string figure = o.get_text("calibration.figure");
    const auto colon = figure.find(':');
    if (colon == std::string::npos || colon == 0 || colon + 1 == figure.size())
        throw InputError(source + ": calibration.figure = '" + figure +
                         "' must be STAGE:KEY, e.g. generate:packing_fraction_measurement_circles");
    s.stage = figure.substr(0, colon);
    s.key = figure.substr(colon + 1);
    const auto stage_list = split(s.stages, ',');
    if (std::find(stage_list.begin(), stage_list.end(), s.stage) == stage_list.end())
        throw InputError(source + ": calibration.figure's stage '" + s.stage +
                         "' is not among calibration.stages = '" + s.stages + "'");
    std::istringstream ov(o.get_text("calibration.overrides"));
    for (std::string t; ov >> t;) {
        if (t.rfind("--", 0) != 0)
            throw InputError(source + ": calibration.overrides: '" + t +
                             "' is not an option (expected --section.key=value)");
        // What the calibration sets itself: an override of it would run every evaluation alike
        // (the last value wins) or put the runs elsewhere.
        const std::string key =
            t.substr(2, t.find('=') == std::string::npos ? std::string::npos : t.find('=') - 2);
        if (key == s.parameter || key == "out" || key == "force" || key == "workflow.stages")
            throw InputError(source + ": calibration.overrides: '" + t +
                             "' sets what the calibration sets for each evaluation (" +
                             (key == s.parameter ? "calibration.parameter" : "--" + key) + ")");
        s.overrides.push_back(t);
    }
    const auto workflows = split(o.get_text("calibration.workflows"), ',');
    const auto target_text = split(o.get_text("calibration.targets"), ',');
    if (workflows.empty())
        throw InputError(source + ": calibration.workflows is empty (the workflows to calibrate)");
    if (target_text.size() != workflows.size())
        throw InputError(source + ": calibration.targets has " +
                         std::to_string(target_text.size()) + " values for " +
                         std::to_string(workflows.size()) +
                         " calibration.workflows (one target per workflow)");
    std::vector<Case> cases;
    for (size_t i = 0; i < workflows.size(); ++i) {
        Case c;
        c.workflow = resolve_workflow(workflows[i], wf).lexically_normal();
        c.name = c.workflow.stem().string();
        auto taken = [&](const std::string& n) {
            return std::any_of(cases.begin(), cases.end(),
                               [&](const Case& earlier) { return earlier.name == n; });
        };
        for (int suffix = 2; taken(c.name); ++suffix)
            c.name = c.workflow.stem().string() + "_" + std::to_string(suffix);
        try {
            size_t used = 0;
            c.target = std::stod(target_text[i], &used);
            if (used != target_text[i].size() || !std::isfinite(c.target))
                throw std::invalid_argument("");
        } catch (const std::exception&) {
            throw InputError(source + ": calibration.targets: '" + target_text[i] + "' (for " +
                             workflows[i] + ") is not a number");
        }
        cases.push_back(std::move(c));
    }

    RunDirectory rd(out);
    write_file_atomic(rd.file("input.ini"), "# from " + fs::absolute(wf.path).string() + "\n" +
                                                "[workflow]\nkind = calibration\n" + wf.body);
    const std::string self = (fs::path(bin_dir()) / "mush").string();
    const double t0 = wall_seconds();
    double eval_wall_total = 0;
    int evals_done = 0;
    for (size_t ci = 0; ci < cases.size(); ++ci) {
        Case& c = cases[ci];
        rd.log().line("calibration " + c.name + ": " + c.workflow.string() + ", target " +
                      number(c.target));
        auto eval_dir = [&](size_t k) {
            char leaf[32];
            std::snprintf(leaf, sizeof leaf, "eval_%02zu", k);
            return rd.path() / c.name / leaf;
        };
        auto evaluate = [&](double x) {
            const size_t k = c.dirs.size();
            const fs::path dir = eval_dir(k);
            std::vector<std::string> argv = {self,
                                             "run",
                                             c.workflow.string(),
                                             "--out",
                                             dir.string(),
                                             "--workflow.stages=" + s.stages,
                                             "--" + s.parameter + "=" + number(x)};
            argv.insert(argv.end(), s.overrides.begin(), s.overrides.end());
            if (force)
                argv.push_back("--force");
            std::printf("calibration %s: evaluation %zu (at most %d): %s = %s\n", c.name.c_str(),
                        k + 1, s.max_evaluations, s.parameter.c_str(), number(x).c_str());
            rd.log().line("  evaluation " + std::to_string(k + 1) + ": " + s.parameter + " = " +
                          number(x) + " -> " + dir.string());
            const double e0 = wall_seconds();
            const int rc = run_foreground(argv);
            const double e_wall = wall_seconds() - e0;
            if (rc != 0)
                throw RuntimeFailure("calibration " + c.name + ": the run at " + s.parameter +
                                     " = " + number(x) + " failed with status " +
                                     std::to_string(rc) + "; see " + dir.string());
            const double f = read_figure(dir, s.stage, s.key);
            c.dirs.push_back(fs::relative(dir, rd.path()).string());
            c.wall_s.push_back(e_wall);
            c.made.push_back({x, f});
            eval_wall_total += e_wall;
            ++evals_done;
            // At most: the evaluations this workflow may still make and those of the rest.
            const double left = double(s.max_evaluations - int(k) - 1) +
                                double(s.max_evaluations) * double(cases.size() - ci - 1);
            std::printf("calibration %s: %s = %s -> %s = %s (target %s), %.0f s; at most %s "
                        "left\n",
                        c.name.c_str(), s.parameter.c_str(), number(x).c_str(), s.key.c_str(),
                        number(f).c_str(), number(c.target).c_str(), e_wall,
                        format_duration(left * eval_wall_total / evals_done).c_str());
            rd.log().line("    " + s.key + " = " + number(f) + " (" + number(e_wall) + " s)");
            return f;
        };
        // A run that fails (or a figure that is not there) ends the case with what it has:
        // the evaluations made so far are kept and written.
        auto keep_what_was_made = [&](const std::exception& e) {
            c.failure = e.what();
            c.search.evaluations = c.made;
            choose_nearest(c.search, c.target);
        };
        try {
            c.search = calibrate_scalar(evaluate, c.target, s.lower, s.upper, s.tolerance,
                                        s.parameter_tolerance, s.max_evaluations);
        } catch (const RuntimeFailure& e) {
            keep_what_was_made(e);
        } catch (const InputError& e) {
            keep_what_was_made(e);
            write_outputs(rd, wf, s, cases, wall_seconds() - t0);
            throw;
        }
        // Folders of evaluations beyond this search's, left by a longer earlier one (a failed
        // run's folder stays for its log).
        for (size_t k = c.made.size(); c.failure.empty(); ++k) {
            const fs::path stale = eval_dir(k);
            std::error_code ec;
            if (!fs::exists(stale, ec))
                break;
            fs::remove_all(stale, ec);
            rd.log().line("removed " + stale.string() + " (an earlier, longer search's)");
        }
        rd.log().line("calibration " + c.name + ": " +
                      (c.failure.empty() ? c.search.status : c.failure));
        write_outputs(rd, wf, s, cases, wall_seconds() - t0);
    }

    bool all = true;
    for (const Case& c : cases) {
        if (c.failure.empty() && c.search.converged()) {
            std::printf("calibration %s: %s = %s gives %s = %s (target %s)\n", c.name.c_str(),
                        s.parameter.c_str(), number(c.search.x).c_str(), s.key.c_str(),
                        number(c.search.figure).c_str(), number(c.target).c_str());
            continue;
        }
        all = false;
        std::string why = c.failure;
        if (why.empty()) {
            why = c.search.status;
            if (c.search.status == "not bracketed" && c.search.evaluations.size() >= 2)
                why += ": " + s.key + " is " + number(c.search.evaluations[0].figure) + " at " +
                       number(s.lower) + " and " + number(c.search.evaluations[1].figure) + " at " +
                       number(s.upper) + ", both on one side of the target " + number(c.target) +
                       "; no value of " + s.parameter + " in [" + number(s.lower) + ", " +
                       number(s.upper) + "] reaches it";
            else if (c.search.status == "bracket closed")
                why += ": " + s.key + " jumps across the target " + number(c.target) + " between " +
                       s.parameter + " = " + number(c.search.bracket_lower) + " and " +
                       number(c.search.bracket_upper) + " (nearest " + number(c.search.figure) +
                       "); a tolerance below the figure's own " + "scatter cannot be met";
            else
                why += ": nearest " + s.key + " " + number(c.search.figure) + " at " + s.parameter +
                       " = " + number(c.search.x) + " (target " + number(c.target) +
                       ", tolerance " + number(s.tolerance) + ")";
        }
        std::fprintf(stderr, "calibration %s: %s\n", c.name.c_str(), why.c_str());
    }
    std::printf("mush run: calibration done; summary in %s/summary.json, the commands in "
                "%s/calibrated.txt\n",
                out.c_str(), out.c_str());
    return all ? 0 : 1;
}

} // namespace mush::driver

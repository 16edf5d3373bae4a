#include "staged_run.hpp"

#include "child_process.hpp"
#include "commands.hpp"
#include "common/error.hpp"
#include "common/h5io.hpp"
#include "common/ini_text.hpp"
#include "common/run_directory.hpp"
#include "common/text.hpp"
#include "ini_split.hpp"
#include "mush/version.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <unistd.h>

namespace fs = std::filesystem;

namespace mush::driver {

namespace {

struct Stage {
    std::string name;              // generate, shear, analyse
    std::vector<std::string> argv; // the program and its arguments
    std::string input_text;        // what the stage reads besides argv (INI text)
    fs::path dir;                  // its output folder
    fs::path product;              // the file whose presence means the stage completed
};

std::string exe(const std::string& name) {
    std::string p = (fs::path(bin_dir()) / name).string();
    if (::access(p.c_str(), X_OK) != 0)
        throw RuntimeFailure("this workflow needs " + p + ", which is not built");
    return p;
}

// The value of `key` in `[section]` of an INI text, or of --section.key=value among the
// arguments (which win), or `fallback`.
double ini_real(const std::string& text, const std::vector<std::string>& args,
                const std::string& section, const std::string& key, double fallback) {
    const std::string flag = "--" + section + "." + key + "=";
    for (auto it = args.rbegin(); it != args.rend(); ++it)
        if (it->rfind(flag, 0) == 0)
            return std::stod(it->substr(flag.size()));
    return ini_number(text, section, key, fallback);
}

// The lattice that covers the generated sample's circles with `margin_m` on every side, as
// mush-couple options: the sample's size follows sample.scale, so a fixed lattice would be
// either too small or mostly idle liquid.
std::vector<std::string> fitted_lattice(const fs::path& sample, double dx, double margin_m) {
    h5::Handle f = h5::open_file(sample);
    std::vector<hsize_t> shape;
    const auto pos = h5::read<double>(f, "circles/position", &shape, 2);
    const auto rad = h5::read<double>(f, "circles/radius");
    double x0 = 1e300, x1 = -1e300, y0 = 1e300, y1 = -1e300;
    for (size_t i = 0; i < rad.size(); ++i) {
        x0 = std::min(x0, pos[2 * i] - rad[i]);
        x1 = std::max(x1, pos[2 * i] + rad[i]);
        y0 = std::min(y0, pos[2 * i + 1] - rad[i]);
        y1 = std::max(y1, pos[2 * i + 1] + rad[i]);
    }
    if (rad.empty())
        throw InputError("sample '" + sample.string() + "' has no circles");
    x0 -= margin_m;
    y0 -= margin_m;
    const long nx = long(std::ceil((x1 + margin_m - x0) / dx));
    const long ny = long(std::ceil((y1 + margin_m - y0) / dx));
    char ox[64], oy[64];
    std::snprintf(ox, sizeof ox, "%.9g", x0);
    std::snprintf(oy, sizeof oy, "%.9g", y0);
    return {"--lattice.nx=" + std::to_string(nx), "--lattice.ny=" + std::to_string(ny),
            std::string("--lattice.origin_x=") + ox, std::string("--lattice.origin_y=") + oy};
}

} // namespace

int run_staged(const WorkflowFile& wf, const std::string& out, const std::vector<std::string>& pass,
               bool force) {
    RunDirectory rd(out);
    const fs::path root(out);
    // The previous run's headline figures go now: written again only when this run succeeds, a
    // failed one would leave them beside this run's input.ini.
    {
        std::error_code ec;
        fs::remove(root / "summary.json", ec);
    }
    const std::string input = (root / "input.ini").string();
    write_file_atomic(input, "# from " + fs::absolute(wf.path).string() + "\n" + wf.body);

    // The DEM's share of the INI for the generate stage, exactly as mush-couple would hand it
    // to the DEM ([dem:sample] becomes [sample]).
    coupler::SplitConfig split = coupler::split_config({input}, pass, {"dem", "lbm"});
    std::vector<Stage> stages;
    for (const auto& name : wf.stages) {
        Stage s;
        s.name = name;
        s.dir = root / name;
        if (name == "generate") {
            fs::create_directories(s.dir);
            const std::string dem_ini = (s.dir / "dem.ini").string();
            write_file_atomic(dem_ini, split.per_role["dem"]);
            s.argv = {exe("mush-dem"), dem_ini};
            for (const auto& o : split.role_overrides["dem"])
                s.argv.push_back(o);
            s.argv.push_back("--run.mode=generate");
            s.argv.push_back("--out=" + s.dir.string());
            s.input_text = split.per_role["dem"];
            s.product = s.dir / "sample.h5";
        } else if (name == "shear") {
            s.argv = {exe("mush-couple"), input};
            s.argv.insert(s.argv.end(), pass.begin(), pass.end());
            if (std::find(wf.stages.begin(), wf.stages.end(), "generate") != wf.stages.end())
                s.argv.push_back("--dem:run.input=" +
                                 fs::absolute(root / "generate" / "sample.h5").string());
            s.argv.push_back("--out=" + s.dir.string());
            s.input_text = wf.body;
            s.product = s.dir / "summary.json";
        } else if (name == "analyse") {
            s.argv = {exe("mush-analyze"), "paper", (root / "shear").string(), "--out",
                      s.dir.string()};
            s.product = s.dir / "summary.json";
        } else {
            throw InputError("file '" + wf.path + "': [workflow] stages: '" + name +
                             "' is not a stage (known: generate, shear, analyse)");
        }
        stages.push_back(std::move(s));
    }

    nlohmann::json summary = nlohmann::json::object();
    summary["program"] = "mush run";
    summary["workflow"] = fs::absolute(wf.path).string();
    std::string upstream; // a stage is current only if the stages before it are
    for (auto& s : stages) {
        if (s.name == "shear" && wf.lattice_margin_m >= 0) {
            // Sized now, from the sample the generate stage has just made or reused.
            if (!fs::exists(root / "generate" / "sample.h5"))
                throw InputError("file '" + wf.path +
                                 "': lattice_margin needs the generate stage before shear");
            const double dx = ini_real(wf.body, pass, "lattice", "dx", 40e-6);
            const auto fit =
                fitted_lattice(root / "generate" / "sample.h5", dx, wf.lattice_margin_m);
            s.argv.insert(s.argv.begin() + 2, fit.begin(), fit.end());
        }
        std::string args_text;
        for (size_t i = 1; i < s.argv.size(); ++i)
            args_text += s.argv[i] + "\n";
        const std::string fp = fingerprint(upstream + "|" + args_text + "|" + s.input_text);
        upstream = fp;
        const fs::path stamp = s.dir / "stage.json";
        bool current = false;
        if (!force && fs::exists(s.product) && fs::exists(stamp)) {
            try {
                current = read_json_file(stamp).value("fingerprint", "") == fp;
            } catch (const std::exception&) {
                current = false;
            }
        }
        nlohmann::json& js = summary["stages"][s.name];
        if (current) {
            rd.log().line("stage " + s.name + ": reused " + s.dir.string() +
                          " (same input; --force reruns it)");
            std::printf("mush run: stage %s reused (%s)\n", s.name.c_str(), s.dir.c_str());
            // The input is the same, the programs may not be: said, not redone (a stage can
            // cost an hour, and most rebuilds change nothing it computes).
            const std::string made_by = read_json_file(stamp).value("build", std::string());
            if (made_by != git_hash) {
                // (stages made before 2026-12-25 did not record their build)
                const std::string note =
                    "stage " + s.name + " was made by " +
                    (made_by.empty() ? std::string("a build that did not record itself")
                                     : "the build of git " + made_by) +
                    "; this is git " + git_hash + " (--force reruns it with this build)";
                rd.log().line("note: " + note);
                std::printf("mush run: note: %s\n", note.c_str());
            }
            js["reused"] = true;
            js["wall_s"] = read_json_file(stamp).value("wall_s", 0.0);
            continue;
        }
        // A stale stamp must not vouch for a half-rewritten folder if this run is interrupted.
        std::error_code ec;
        fs::remove(stamp, ec);
        // What a stage wrote before was made from other input: left in place, its files would
        // mix with the new ones (a shear stage rerun with fewer DEM substeps writes snapshots
        // with other step numbers, and the analysis would read both runs' states).
        if (fs::exists(s.dir)) {
            fs::remove_all(s.dir, ec);
            if (ec)
                throw RuntimeFailure("stage '" + s.name + "': cannot clear " + s.dir.string() +
                                     " before rerunning it: " + ec.message());
            rd.log().line("stage " + s.name + ": cleared " + s.dir.string() +
                          " (made from other input)");
        }
        fs::create_directories(s.dir);
        if (s.name == "generate") // its input file lives in its folder
            write_file_atomic(s.dir / "dem.ini", split.per_role["dem"]);
        rd.log().line("stage " + s.name + ": " + args_text);
        std::printf("mush run: stage %s -> %s\n", s.name.c_str(), s.dir.c_str());
        const double t0 = wall_seconds();
        const int rc = run_foreground(s.argv);
        const double wall = wall_seconds() - t0;
        if (rc != 0) {
            rd.log().line("stage " + s.name + " failed with status " + std::to_string(rc));
            // A component that refused its input before opening its run directory has no log:
            // its message (on stderr, above) is all there is.
            const fs::path stage_log = s.dir / "log.txt";
            throw RuntimeFailure(
                "stage '" + s.name + "' (" + fs::path(s.argv[0]).filename().string() +
                ") failed with status " + std::to_string(rc) +
                (fs::exists(stage_log) ? "; see " + stage_log.string() : "; its message is above"));
        }
        if (!fs::exists(s.product))
            throw RuntimeFailure("stage '" + s.name + "' ended without writing " +
                                 s.product.string());
        rd.write_json(
            (fs::relative(stamp, root)).string(),
            {{"fingerprint", fp}, {"wall_s", wall}, {"argv", s.argv}, {"build", git_hash}});
        js["reused"] = false;
        js["wall_s"] = wall;
        // A later stage that this run leaves out was made from what this stage just replaced.
        const std::vector<std::string> order = {"generate", "shear", "analyse"};
        for (auto later = std::find(order.begin(), order.end(), s.name);
             later != order.end() && ++later != order.end();)
            if (std::find(wf.stages.begin(), wf.stages.end(), *later) == wf.stages.end() &&
                fs::exists(root / *later)) {
                fs::remove_all(root / *later, ec);
                rd.log().line("stage " + *later + ": removed " + (root / *later).string() +
                              " (made from the " + s.name + " this run replaced)");
            }
    }
    // The headline figures are the analysis stage's, when this run has one (ran or reused).
    if (std::find(wf.stages.begin(), wf.stages.end(), "analyse") != wf.stages.end() &&
        fs::exists(root / "analyse" / "summary.json")) {
        try {
            summary["figures"] = read_json_file(root / "analyse" / "summary.json")
                                     .value("figures", nlohmann::json::object());
        } catch (const std::exception& e) {
            throw RuntimeFailure(std::string("cannot read the analysis summary: ") + e.what());
        }
    }
    for (auto& [name, st] : summary["stages"].items())
        summary["wall_s"][name] = st["wall_s"];
    rd.write_json("summary.json", summary);
    std::printf("mush run: done; summary in %s/summary.json\n", out.c_str());
    return 0;
}

} // namespace mush::driver

// mush-analyze paper RUN_DIR [--out DIR] [options]
// The stress-deformation analysis of the paper's Section 3.3 (Fig. 13 a-j) and the maps of
// Figs. 1f, 11, 12 from a run directory of `mush run` / mush-couple (DEM + LBM) or mush-dem
// (DEM only: the liquid outputs are skipped and summary.json says so). See docs/analysis-paper.md.
#include "cli/subcommand.hpp"
#include "common/error.hpp"
#include "common/run_directory.hpp"
#include "paper/paper_analysis.hpp"
#include "paper/paper_report.hpp"

#include <cstdio>
#include <sstream>

namespace mush::analysis::cli {
namespace {

std::vector<double> parse_list(const std::string& s, const std::string& key) {
    std::vector<double> out;
    std::stringstream ss(s);
    std::string item;
    while (std::getline(ss, item, ',')) {
        if (item.empty())
            continue;
        try {
            out.push_back(std::stod(item));
        } catch (const std::exception&) {
            throw InputError("--" + key + ": '" + item + "' is not a number (expected e.g. 5,11)");
        }
    }
    return out;
}

int run_paper(int argc, char** argv) {
    const double t0 = wall_seconds();
    std::vector<char*> rest;
    auto pos = split_positionals(argc, argv, rest);
    Options o("mush-analyze paper",
              "mush-analyze paper RUN_DIR [--out DIR] [options]\nFig. 13 of the paper from a "
              "coupled (or DEM-only) shear run: push-plate stress, volumetric strain (Eq. 12), "
              "mean liquid pressure change (Eq. 13), measurement circles (q-p', e-u_y/d, "
              "e-log p', M), and maps (liquid pressure, liquid speed, force chains, grain "
              "displacement and strain). Writes RUN_DIR/analysis by default.");
    o.real("paper.circle_diameter", 20, "d", "measurement circle diameter (mean grain diameters)",
           0, 1e6, true);
    o.real("paper.circle_gap", 1.5, "d", "gap between the circles and the plate front", 0);
    o.text("paper.circles", "moving",
           "measurement circles move up with the plate front (gap kept) or stay where they are "
           "at u_y = 0",
           {"moving", "fixed"});
    o.real("paper.steady_from", 0.5, "1",
           "critical-state fits use the states with u_y >= this fraction of the final u_y", 0, 1);
    o.text("paper.q_convention", "deviator",
           "q of the headline figures (peak_q, final_q, M_fit, the q-p' plot): deviator "
           "q = s1 - s2 (critical-state soil mechanics, M = 2 sin phi) or mohr-radius "
           "q = (s1 - s2)/2 (M = sin phi); both are written to dem_series.dat",
           {"deviator", "mohr-radius"});
    o.text("paper.maps_at", "5,11", "maps at these u_y / d (when reached), plus the final state");
    o.real("paper.mean_diameter", 0, "m",
           "mean grain diameter d (0: mean_diameter_m of dem/summary.json)", 0);
    o.text("out", "", "output directory (default RUN_DIR/analysis)");
    if (!parse_options(o, rest))
        return 0;
    if (pos.size() != 1)
        throw InputError("paper needs one run directory; got " + std::to_string(pos.size()) +
                         " (usage: mush-analyze paper RUN_DIR [--out DIR])");
    paper::PaperSettings s;
    s.circle_diameter_d = o.get_real("paper.circle_diameter");
    s.gap_d = o.get_real("paper.circle_gap");
    s.circles_follow_plate = o.get_text("paper.circles") == "moving";
    s.steady_from_fraction = o.get_real("paper.steady_from");
    s.map_at_d = parse_list(o.get_text("paper.maps_at"), "paper.maps_at");
    s.mean_diameter_m = o.get_real("paper.mean_diameter");
    s.q_deviator = o.get_text("paper.q_convention") == "deviator";
    const auto inputs = paper::discover_run(pos[0]);
    const std::string out =
        o.get_text("out").empty() ? (inputs.run_dir / "analysis").string() : o.get_text("out");
    RunDirectory rd(out);
    rd.log().line("mush-analyze paper " + pos[0] + ": " + std::to_string(inputs.snapshots.size()) +
                  " snapshots" + (inputs.sample.empty() ? "" : " + sample.h5") + ", " +
                  std::to_string(inputs.fields.size()) + " LBM fields");
    const auto result = paper::analyse_run(inputs, s, &rd.log());
    const auto fig = paper::write_paper_report(result, rd, o.to_json(), t0);
    rd.write_text("config.ini", o.to_ini());
    auto show = [&](const char* k) {
        return !fig.contains(k) || fig[k].is_null() ? std::string("n/a") : fig[k].dump();
    };
    std::printf("paper analysis of %s: %zu DEM states to u_y = %.3g d, %zu LBM fields\n"
                "  peak plate stress %s N/m at %s d; eps_vol final %s; mean dp final %s Pa\n"
                "  plate stress, 0.5 d running mean beyond 1 d: peak %s N/m at %s d, last "
                "diameter %s of it, softens: %s (maximum inside the skipped start: %s)\n"
                "  peak q black %s, blue %s N/m; M (q = %s) %s\n"
                "wrote %s/ (summary.json, dem_series.dat, fig13*.png, maps, paper_fields.h5 + "
                ".xmf)\n",
                pos[0].c_str(), result.dem.size(), result.dem.back().u_over_d, result.liquid.size(),
                show("peak_plate_stress").c_str(), show("peak_plate_stress_at_d").c_str(),
                show("eps_vol_final").c_str(), show("mean_dp_final_Pa").c_str(),
                show("plate_stress_running_peak").c_str(),
                show("plate_stress_running_peak_at_d").c_str(),
                show("plate_stress_last_d_over_peak").c_str(), show("plate_stress_softens").c_str(),
                show("plate_stress_peak_in_startup").c_str(), show("peak_q_black").c_str(),
                show("peak_q_blue").c_str(), s.q_deviator ? "s1-s2" : "(s1-s2)/2",
                show("M_fit").c_str(), out.c_str());
    for (const auto& n : result.notes)
        std::printf("  note: %s\n", n.c_str());
    return 0;
}

} // namespace

void register_paper_command(SubcommandTable& t) {
    t.add({"paper", "Fig. 13 (plate stress, eps_vol, mean dp, circles, M) and maps of a run",
           run_paper});
}

} // namespace mush::analysis::cli

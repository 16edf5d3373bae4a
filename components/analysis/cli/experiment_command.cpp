// mush-analyze experiment DIR [--out RUN]
// The fields and profiles of a grain-liquid radiography experiment directory (experiment.ini +
// raw radiograph stack + dark + open beam): XIP (Eqs. 2-9) and DIC of the sequence, reduced to
// the profiles `mush diagnose` compares (experiment/radiograph_experiment.hpp).
#include "cli/plot.hpp"
#include "cli/subcommand.hpp"
#include "common/error.hpp"
#include "common/plot.hpp"
#include "common/run_directory.hpp"
#include "experiment/radiograph_experiment.hpp"
#include "tiff/tiff_io.hpp"

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace mush::analysis::cli {
namespace {

namespace fs = std::filesystem;

int run_experiment(int argc, char** argv) {
    std::vector<char*> rest;
    const auto pos = split_positionals(argc, argv, rest);
    Options o("mush-analyze experiment",
              "mush-analyze experiment DIR [--out RUN]\nXIP and DIC fields and profiles of the "
              "experiment directory DIR (DIR/experiment.ini declares the experiment; the "
              "radiographs, dark and open-beam images are named there, relative to DIR).");
    o.text("out", "experiment_run", "run directory");
    o.integer("bins", 8, "1", "points per profile", 2, 1000);
    if (!parse_options(o, rest))
        return 0;
    if (pos.size() != 1)
        throw InputError("experiment needs one experiment directory, got " +
                         std::to_string(pos.size()) + " arguments");
    const fs::path dir = pos[0];
    const fs::path ini = dir / "experiment.ini";
    if (!fs::exists(ini))
        throw InputError("experiment: '" + dir.string() + "' has no experiment.ini");
    Options e("experiment.ini", "declared experiment");
    declare_experiment_options(e, true);
    e.parse_file(ini.string());
    const ExperimentDeclaration d = experiment_declaration(e);
    const ImageStack raw = read_tiff(dir / e.get_text("experiment.stack"));
    const Image dark = read_tiff_image(dir / e.get_text("experiment.dark"));
    const Image open = read_tiff_image(dir / e.get_text("experiment.open_beam"));
    const ExperimentAnalysis a = analyse_experiment(raw, dark, open, d, int(o.get_integer("bins")));

    RunDirectory rd(o.get_text("out"));
    std::ostringstream csv;
    csv << "group,label,coordinate_m,value\n";
    for (size_t i = 0; i < a.profiles.size(); ++i)
        csv << a.profiles.group[i] << "," << a.profiles.labels[i] << ","
            << a.profiles.coordinate_m[i] << "," << a.profiles.value[i] << "\n";
    rd.write_text("profiles.csv", csv.str());
    std::ostringstream dp;
    dp << "# Eq. 11 scan of the last frame: Y (m ahead of the plate), delta (m), delta/u_p\n";
    const auto rel = a.delta_last.relative();
    for (size_t i = 0; i < rel.size(); ++i)
        dp << a.delta_last.Y_m[i] << " " << a.delta_last.delta_m[i] << " " << rel[i] << "\n";
    rd.write_text("delta_profile.dat", dp.str());
    write_dic_csv(rd.file("dic_last.csv"), a.dic.back());
    write_tiff(rd.file("eps_vol_last.tif"), a.eps_vol.back(), 32, d.pixel_size_m);
    plot_map(rd, "eps_vol_last", a.eps_vol.back(), 1, "volumetric strain, last frame (Eq. 9)",
             "eps_vol", d.pixel_size_m);
    // One panel per profile group, the data kept in profiles.csv.
    std::ostringstream gp;
    gp << gnuplot_preamble("profiles", 1200, 800)
       << "set datafile separator ','\nset multiplot layout 2,3\n";
    for (const char* g : {"delta_ahead", "uy_near", "uy_far", "ux_mid", "eps_vol"})
        gp << "set title '" << g << "'\nset xlabel 'position [m]'\nplot 'profiles.csv' using "
           << "(strcol(1) eq '" << g << "' ? $3 : 1/0):4 with linespoints notitle\n";
    gp << "unset multiplot\n";
    draw_plot(rd.path(), "profiles", gp.str());

    Summary sum;
    sum.program("mush-analyze experiment");
    sum.config(o.to_json());
    sum.set("experiment", fs::absolute(dir).string());
    sum.set("frames", raw.size());
    sum.set("g_S0", a.g_S0);
    sum.set("L_alloy0_m", a.L_alloy0_m);
    sum.set("plate_displacement_last_m", a.plate_displacement_m.back());
    sum.set("dic_valid_fraction_last", a.dic_valid_fraction);
    sum.set("dic_subset_px", a.subset_px);
    sum.set("dic_step_px", a.step_px);
    sum.set("rev_px", a.rev_px);
    if (!a.drift_x_m.empty()) { // registered on the declared fiducials
        sum.set("drift_x_m", a.drift_x_m);
        sum.set("drift_y_m", a.drift_y_m);
        sum.set("drift_marker_spread_m", a.drift_spread_m);
        std::printf("experiment %s: registered on %zu fiducials, drift at the last frame %.2f, "
                    "%.2f um (x, y up)\n",
                    dir.c_str(), d.fiducials.x_m.size(), a.drift_x_m.back() * 1e6,
                    a.drift_y_m.back() * 1e6);
    }
    nlohmann::json prof = nlohmann::json::object();
    for (size_t i = 0; i < a.profiles.size(); ++i)
        prof[a.profiles.labels[i]] = a.profiles.value[i];
    sum.set("profiles", prof);
    sum.wall_time("analysis", a.wall_s);
    sum.write(rd);
    std::printf("experiment %s: %zu frames, g_S^0 = %.4f, L_alloy^0 = %.1f um, DIC valid %.0f%% "
                "(subset %d px, step %d px), u_p = %.1f um\nwrote %s/ (profiles.csv, "
                "delta_profile.dat, dic_last.csv, eps_vol_last.tif, profiles.png, summary.json)\n",
                dir.c_str(), raw.size(), a.g_S0, a.L_alloy0_m * 1e6, 100 * a.dic_valid_fraction,
                a.subset_px, a.step_px, a.plate_displacement_m.back() * 1e6,
                o.get_text("out").c_str());
    return 0;
}

} // namespace

void register_experiment_command(SubcommandTable& t) {
    t.add({"experiment", "XIP + DIC fields and profiles of a grain-liquid experiment directory",
           run_experiment});
}

} // namespace mush::analysis::cli

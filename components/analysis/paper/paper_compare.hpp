#pragma once
// Compares several analysed runs (the paper's simulations A-D) in one set of plots: Fig. 13a-c
// overlays, the q-p' and e-u_y/d curves of the black circles, and the final (p', e) points of
// both circles of every run in e - log p' with the critical state line e = Gamma - lambda ln p'
// fitted across the runs (GSL). Writes compare.md (a markdown table of the headline figures),
// summary.json, the PNGs and, for each run, a copy of the data files the plots read.
#include "common/run_directory.hpp"

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace mush::analysis::paper {

struct AnalysedRun {
    std::string name;               // label in the plots and the table
    std::filesystem::path analysis; // the directory mush-analyze paper wrote
    nlohmann::json figures;         // its summary.json "figures"
};

// `dir` is either an analysis directory (has summary.json from mush-analyze paper) or a run
// directory holding analysis/. InputError otherwise (says to run `mush-analyze paper` first).
AnalysedRun load_analysed_run(const std::filesystem::path& dir, const std::string& name);

// The label of each run directory: names[k] if given, else the directory's name, or the
// name of the folder above a stage directory (`analysis`, which mush-analyze paper writes, or
// `analyse`, which mush run writes); characters other than letters, digits, '-', '_' and '.'
// become '_'. Two runs with one label would overwrite each other's files: InputError naming
// both directories.
std::vector<std::string> run_labels(const std::vector<std::string>& dirs,
                                    const std::vector<std::string>& names);

// Returns the summary figures written.
nlohmann::json compare_runs(const std::vector<AnalysedRun>& runs, RunDirectory& rd);

// The markdown table of the headline figures.
std::string compare_table(const std::vector<AnalysedRun>& runs);

// Two runs of one case with different components (e.g. mush-lbm and mush-darcy): the plate
// stress, eps_vol and mean dp curves side by side and their differences b - a on a's u_y/d
// points inside the common range (b interpolated linearly, GSL). Writes difference_<q>.dat,
// difference.gp/.png (curves above, differences below) and returns the metrics per quantity:
// points, rms and max abs difference, rms of a, final a and b; for the plate stress also the
// rms difference of the curves smoothed over 0.5 d (the contact stress is noisy at small scale).
nlohmann::json difference_runs(const AnalysedRun& a, const AnalysedRun& b, RunDirectory& rd);
std::string difference_table(const AnalysedRun& a, const AnalysedRun& b,
                             const nlohmann::json& metrics);

} // namespace mush::analysis::paper

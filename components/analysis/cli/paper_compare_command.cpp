// mush-analyze paper-compare DIR_A DIR_B ... [--names A,B,...] [--out DIR]
// Overlays the paper analyses of several runs (simulations A-D): Fig. 13a-c, q-p', e-u_y/d, and
// the final e - log p' points with the critical state line fitted across them; compare.md holds
// the table of headline figures. Each DIR is an analysis directory or a run holding analysis/.
#include "cli/subcommand.hpp"
#include "common/error.hpp"
#include "paper/paper_compare.hpp"

#include <cstdio>
#include <fstream>
#include <sstream>

namespace mush::analysis::cli {
namespace {

int run_paper_compare(int argc, char** argv) {
    std::vector<char*> rest;
    auto pos = split_positionals(argc, argv, rest);
    Options o("mush-analyze paper-compare",
              "mush-analyze paper-compare DIR_A DIR_B ... [--names A,B,...] [--out DIR]\n"
              "Overlays analysed runs (mush-analyze paper) in one set of Fig. 13 plots and a "
              "markdown table (compare.md).");
    o.text("names", "", "comma-separated labels, one per DIR (default: the directory names)");
    o.text("out", "paper_compare", "output directory");
    o.flag("difference", false,
           "two runs of one case (e.g. mush-lbm and mush-darcy): also the plate stress, eps_vol "
           "and mean dp curves side by side with their differences (difference.png, "
           "difference_*.dat, summary.json 'difference', compare.md)");
    if (!parse_options(o, rest))
        return 0;
    if (pos.empty())
        throw InputError("paper-compare needs at least one analysed run directory");
    std::vector<std::string> names;
    {
        std::stringstream ss(o.get_text("names"));
        std::string n;
        while (std::getline(ss, n, ','))
            if (!n.empty())
                names.push_back(n);
    }
    const std::vector<std::string> labels = paper::run_labels(pos, names);
    std::vector<paper::AnalysedRun> runs;
    for (size_t k = 0; k < pos.size(); ++k)
        runs.push_back(paper::load_analysed_run(pos[k], labels[k]));
    const bool difference = o.get_flag("difference");
    if (difference && runs.size() != 2)
        throw InputError("--difference compares exactly two runs, got " +
                         std::to_string(runs.size()));
    RunDirectory rd(o.get_text("out"));
    auto fig = paper::compare_runs(runs, rd);
    std::printf("%s", paper::compare_table(runs).c_str());
    if (difference) {
        const auto metrics = paper::difference_runs(runs[0], runs[1], rd);
        const std::string table = paper::difference_table(runs[0], runs[1], metrics);
        fig["difference"] = metrics;
        Summary s;
        s.program("mush-analyze paper-compare");
        for (auto it = fig.begin(); it != fig.end(); ++it)
            s.set(it.key(), it.value());
        s.write(rd);
        std::ifstream md(rd.file("compare.md"));
        std::stringstream all;
        all << md.rdbuf() << table;
        rd.write_text("compare.md", all.str());
        std::printf("%s", table.c_str());
    }
    if (!fig["csl_lambda"].is_null())
        std::printf("CSL across runs: e = %.5g - %.5g ln p'\n", fig["csl_gamma"].get<double>(),
                    fig["csl_lambda"].get<double>());
    std::printf("wrote %s/ (compare.md, compare_fig13*.png, summary.json)\n",
                o.get_text("out").c_str());
    return 0;
}

} // namespace

void register_paper_compare_command(SubcommandTable& t) {
    t.add({"paper-compare", "overlay several `paper` analyses (runs A-D): Fig. 13 and a table",
           run_paper_compare});
}

} // namespace mush::analysis::cli

// mush-analyze dic REF DEF [--subset N] [--step N] [--out FILE]
// mush-analyze dic --stack FILE [--out DIR]
#include "cli/subcommand.hpp"
#include "common/error.hpp"
#include "common/run_directory.hpp"
#include "dic/correlate.hpp"
#include "dic/sequence.hpp"
#include "image/hdf5_stack.hpp"

#include <cstdio>

namespace mush::analysis::cli {
namespace {

void declare_dic_options(Options& o) {
    o.integer("subset", 35, "px", "side of the square subset (odd)", 5, 4001);
    o.integer("step", 25, "px", "distance between calculation points", 1, 4000);
    o.real("grain_size", 0, "px",
           "mean grain size d; if > 0 sets subset = nearest odd of sqrt(10) d and step = "
           "sqrt(10) d / 4 (paper Table 2)",
           0, 1e5);
    o.integer("search", 16, "px", "integer ZNCC search radius around the guess", 0, 2000);
    o.real("guess_u", 0, "px", "initial guess of u for the seed search");
    o.real("guess_v", 0, "px", "initial guess of v for the seed search");
    o.real("min_zncc", 0.7, "1", "reject points correlating worse", -1, 1);
    o.integer("max_iterations", 50, "1", "Gauss-Newton iterations per subset", 1, 1000);
    o.real("convergence", 1e-4, "px", "stop when the subset corners move less per iteration", 0,
           1, true);
    o.integer("strain_window", 1, "1", "half-width in grid points of the strain plane fit", 1, 20);
    o.real("prefilter_sigma", 0.8, "px", "Gaussian low-pass of both images before correlation", 0,
           10);
    o.text("stack", "", "image stack (TIFF or HDF5): correlate frame k-1 -> k and sum");
    o.text("out", "", "output: CSV file for a pair (default dic.csv), run directory for --stack");
}

DicSettings settings_from(const Options& o) {
    DicSettings s;
    s.subset = static_cast<int>(o.get_integer("subset"));
    s.step = static_cast<int>(o.get_integer("step"));
    if (o.get_real("grain_size") > 0) {
        s.subset = paper_subset_px(o.get_real("grain_size"));
        s.step = paper_step_px(o.get_real("grain_size"));
    }
    if (s.subset % 2 == 0)
        throw InputError("--subset " + std::to_string(s.subset) + ": must be odd");
    s.search_radius = static_cast<int>(o.get_integer("search"));
    s.guess_u = o.get_real("guess_u");
    s.guess_v = o.get_real("guess_v");
    s.min_zncc = o.get_real("min_zncc");
    s.max_iterations = static_cast<int>(o.get_integer("max_iterations"));
    s.convergence_px = o.get_real("convergence");
    s.strain_window = static_cast<int>(o.get_integer("strain_window"));
    s.prefilter_sigma_px = o.get_real("prefilter_sigma");
    return s;
}

int run_dic(int argc, char** argv) {
    std::vector<char*> rest;
    auto pos = split_positionals(argc, argv, rest);
    Options o("mush-analyze dic",
              "mush-analyze dic REF DEF [--subset N] [--step N] [--out FILE.csv]\n"
              "       mush-analyze dic --stack FILE [--out DIR]\n"
              "Subset DIC: ZNCC integer search, IC-GN with first-order shape functions on a "
              "bicubic B-spline; CSV x,y,u,v,exx,eyy,exy,quality in px of the reference image.");
    declare_dic_options(o);
    if (!parse_options(o, rest))
        return 0;
    const DicSettings s = settings_from(o);
    const std::string stack = o.get_text("stack");
    if (!stack.empty()) {
        if (!pos.empty())
            throw InputError("give either REF DEF or --stack FILE, not both");
        const std::string out = o.get_text("out").empty() ? "dic_run" : o.get_text("out");
        SequenceReport rep = correlate_sequence(read_stack(stack), s, out, o.to_json());
        std::printf("correlated %zu frame pairs of %s (subset %d px, step %d px): %zu points per "
                    "frame, %.1f%% valid on average, %.2f s\nwrote %s/ (dic.h5 + dic.xmf, "
                    "dic_NNNN.csv, summary.json, log.txt)\n",
                    rep.pairs, stack.c_str(), s.subset, s.step, rep.points,
                    100 * rep.mean_valid_fraction, rep.wall_s, out.c_str());
        return 0;
    }
    if (pos.size() != 2)
        throw InputError("dic needs two images REF DEF (or --stack FILE); got " +
                         std::to_string(pos.size()) + " file names");
    const Image ref = read_image(pos[0]), def = read_image(pos[1]);
    DicStats st;
    const DicField f = correlate(ref, def, s, &st);
    const std::string out = o.get_text("out").empty() ? "dic.csv" : o.get_text("out");
    write_dic_csv(out, f);
    std::printf("correlated %s -> %s: subset %d px, step %d px, %zu of %zu points valid "
                "(mean ZNCC %.4f, %.2f GN iterations, %zu integer searches), %.2f s\nwrote %s\n",
                pos[0].c_str(), pos[1].c_str(), s.subset, s.step, st.valid, st.points,
                st.mean_zncc, st.mean_iterations, st.searched, st.wall_s, out.c_str());
    return 0;
}

} // namespace

void register_dic_command(SubcommandTable& t) {
    t.add({"dic", "digital image correlation of an image pair or a stack", run_dic});
}

} // namespace mush::analysis::cli

// mush-analyze xip STACK [--dark FILE] [--open_beam FILE] [--grain_size d] [--out DIR]
// X-ray intensity processing of a radiograph sequence: frame 0 is the reference (Eqs. 2-4),
// every later frame gives L_alloy^n, g_S,REV^n and eps_vol^n (Eqs. 5-9).
#include "cli/plot.hpp"
#include "cli/subcommand.hpp"
#include "common/error.hpp"
#include "common/h5io.hpp"
#include "common/run_directory.hpp"
#include "common/xdmf.hpp"
#include "dic/sequence.hpp"
#include "image/hdf5_stack.hpp"
#include "normalize/normalize.hpp"
#include "xip/xip.hpp"

#include <cmath>
#include <cstdio>
#include <filesystem>

namespace mush::analysis::cli {
namespace {

// Per-pixel displacement magnitude (px) from a DIC grid (bilinear; NaN outside the grid).
Image displacement_magnitude(const DicField& f, int w, int h) {
    std::vector<double> mag(f.size());
    for (size_t k = 0; k < f.size(); ++k)
        mag[k] = std::hypot(f.u[k], f.v[k]);
    Image im(w, h);
    for (int j = 0; j < h; ++j)
        for (int i = 0; i < w; ++i)
            im.at(i, j) = static_cast<float>(sample_grid(f, mag, i, j));
    return im;
}

Region parse_region(const std::string& s) {
    Region r;
    if (s.empty())
        return r;
    if (std::sscanf(s.c_str(), "%d,%d,%d,%d", &r.x0, &r.y0, &r.width, &r.height) != 4)
        throw InputError("--dose_region '" + s + "': expected x0,y0,width,height in px");
    return r;
}

int run_xip(int argc, char** argv) {
    std::vector<char*> rest;
    auto pos = split_positionals(argc, argv, rest);
    Options o("mush-analyze xip",
              "mush-analyze xip STACK [--dark FILE] [--open_beam FILE] [--grain_size d] [--out "
              "DIR]\nX-ray intensity processing (paper Eqs. 2-9): L_S/L_alloy, g_S^0, sample "
              "thickness, g_S,REV and volumetric strain per frame; frame 0 is the reference.");
    o.text("dark", "", "dark-current image (TIFF/HDF5); with --open_beam: flat-field correction");
    o.text("open_beam", "", "open-beam (flat-field) image");
    o.text("dose_region", "", "x0,y0,width,height px of constant transmission (dose reference)");
    o.real("outliers", 0, "sigma", "replace pixels this many robust sigmas from the 3x3 median",
           0);
    o.real("grain_size", 52, "px", "mean grain size d (REV, rolling-ball radius derive from it)",
           1, 1e4);
    o.real("mu_liquid", 4910, "1/m", "mu_L (Table 1)", 0, 1e7, true);
    o.real("mu_solid", 2130, "1/m", "mu_S (Table 1)", 0, 1e7, true);
    o.real("r_L", 1.0, "1", "multiplier on the rolling-ball minimum image", 0, 10, true);
    o.real("r_S", 1.0, "1", "multiplier on the rolling-ball maximum image", 0, 10, true);
    o.integer("rev", 0, "px", "REV side; 0: nearest odd of sqrt(10) d", 0);
    o.real("ball_radius", 0, "px", "rolling-ball radius; 0: round(sqrt(10) d / 2)", 0);
    o.real("ball_presmooth", 1.0, "px", "Gaussian smoothing before the ball; 0: ImageJ 3x3", 0);
    o.real("range_tolerance", 3.0, "sigma", "noise tolerance of the [0,1] flagging; 0: strict", 0);
    o.real("pixel_size", 0, "m", "pixel size; 0: from the stack (else 2.5e-6)", 0);
    o.real("plate_displacement", 0, "m", "push-plate displacement per frame (criteria a, c)", 0);
    o.integer("exclude_top_rows", 0, "px", "rows outside the sample", 0);
    o.text("dic", "", "run directory of `mush-analyze dic --stack` on the same stack: its "
                      "dic_NNNN.csv give the grain displacement for criteria (a) and (c)");
    o.text("out", "xip_run", "run directory");
    if (!parse_options(o, rest))
        return 0;
    if (pos.size() != 1)
        throw InputError("xip needs one image stack (TIFF or HDF5); got " +
                         std::to_string(pos.size()) + " file names");
    const double t0 = wall_seconds();
    ImageStack st = read_stack(pos[0]);
    XipSettings s;
    s.grain_size_px = o.get_real("grain_size");
    s.mu_liquid_per_m = o.get_real("mu_liquid");
    s.mu_solid_per_m = o.get_real("mu_solid");
    s.r_L = o.get_real("r_L");
    s.r_S = o.get_real("r_S");
    s.rev_px = static_cast<int>(o.get_integer("rev"));
    s.ball_radius_px = o.get_real("ball_radius");
    s.ball_presmooth_sigma_px = o.get_real("ball_presmooth");
    s.range_tolerance_sigmas = o.get_real("range_tolerance");
    s.pixel_size_m = o.get_real("pixel_size") > 0   ? o.get_real("pixel_size")
                     : st.pixel_size_m > 0          ? st.pixel_size_m
                                                    : 2.5e-6;
    s.exclude_top_rows = static_cast<int>(o.get_integer("exclude_top_rows"));

    RunDirectory rd(o.get_text("out"));
    const bool flat = !o.get_text("dark").empty() || !o.get_text("open_beam").empty();
    if (flat) {
        if (o.get_text("dark").empty() || o.get_text("open_beam").empty())
            throw InputError("flat-field correction needs both --dark and --open_beam");
        const Image dark = read_image(o.get_text("dark")), open = read_image(o.get_text("open_beam"));
        NormalizationSettings ns;
        ns.dose_region = parse_region(o.get_text("dose_region"));
        ns.outlier_threshold = o.get_real("outliers");
        for (size_t k = 0; k < st.size(); ++k) {
            NormalizationReport rep;
            st.frames[k] = normalize_intensity(st.frames[k], dark, open, ns, &rep);
            if (k == 0)
                ns.dose_reference = rep.dose_region_mean;
            rd.log().line("frame " + std::to_string(k) + ": dose factor " +
                          std::to_string(rep.dose_factor) + ", " + std::to_string(rep.outliers) +
                          " outliers replaced");
        }
    }
    const XipReference ref = xip_reference(st.frames[0], s);
    rd.log().line("reference: g_S^0 = " + std::to_string(ref.g_S) + ", L_alloy^0 = " +
                  std::to_string(ref.L_alloy * 1e6) + " um, " + std::to_string(ref.flagged) +
                  " pixels flagged");
    AtomicFile af(rd.file("xip.h5"));
    xdmf::Collection coll("xip");
    std::string points_csv = "frame,x_px,y_px,thickness_m,criterion\n";
    Image last_eps;
    {
        h5::Handle f = h5::create_file(af.temp_path());
        const std::vector<hsize_t> dims{hsize_t(st.height()), hsize_t(st.width())};
        auto add_grid = [&](size_t k, const std::string& g, std::vector<std::string> names) {
            xdmf::UniformGrid2D grid;
            grid.time = std::isfinite(st.info[k].time_s) ? st.info[k].time_s : double(k);
            grid.nx = st.width();
            grid.ny = st.height();
            grid.dx = grid.dy = s.pixel_size_m;
            for (const auto& n : names)
                grid.attributes.push_back({n, "xip.h5:/" + g + "/" + n,
                                           {size_t(st.height()), size_t(st.width())}, false,
                                           "Float", 4});
            coll.add(grid);
        };
        h5::Handle g0 = h5::open_or_create_group(f, "frame_0000");
        h5::write(g0, "solid_ratio", ref.ratio.pixels, dims, "1");
        h5::write(g0, "g_rev", ref.g_rev.pixels, dims, "1");
        h5::write(g0, "I_L", ref.I_L.pixels, dims, "1");
        h5::write(g0, "I_S", ref.I_S.pixels, dims, "1");
        h5::attr(g0, "g_S", ref.g_S);
        h5::attr(g0, "L_alloy", ref.L_alloy);
        add_grid(0, "frame_0000", {"solid_ratio", "g_rev", "I_L", "I_S"});
        for (size_t k = 1; k < st.size(); ++k) {
            const double plate = o.get_real("plate_displacement") * double(k);
            Image disp;
            bool have_disp = false;
            if (!o.get_text("dic").empty()) {
                char csv[32];
                std::snprintf(csv, sizeof csv, "dic_%04zu.csv", k);
                const auto path = std::filesystem::path(o.get_text("dic")) / csv;
                if (!std::filesystem::exists(path))
                    throw InputError("--dic: '" + path.string() + "' missing for frame " +
                                     std::to_string(k));
                disp = displacement_magnitude(read_dic_csv(path), st.width(), st.height());
                have_disp = true;
            }
            const XipFrame fr = xip_frame(ref, st.frames[k], s, have_disp ? &disp : nullptr, plate);
            char name[32];
            std::snprintf(name, sizeof name, "frame_%04zu", k);
            h5::Handle g = h5::open_or_create_group(f, name);
            h5::write(g, "solid_ratio", fr.ratio.pixels, dims, "1");
            h5::write(g, "g_rev", fr.g_rev.pixels, dims, "1");
            h5::write(g, "eps_vol", fr.eps_vol.pixels, dims, "1");
            h5::write(g, "thickness", fr.thickness.pixels, dims, "m");
            add_grid(k, name, {"solid_ratio", "g_rev", "eps_vol", "thickness"});
            for (const auto& p : fr.points)
                points_csv += std::to_string(k) + "," + std::to_string(p.x) + "," +
                              std::to_string(p.y) + "," + std::to_string(p.thickness_m) + "," +
                              std::to_string(static_cast<int>(p.criterion)) + "\n";
            rd.log().line(std::string(name) + ": " + std::to_string(fr.points.size()) +
                          " thickness points, " + std::to_string(fr.flagged) + " pixels flagged");
            last_eps = fr.eps_vol;
        }
        h5::attr(f, "pixel_size", s.pixel_size_m);
    }
    af.commit();
    coll.write(rd.file("xip.xmf"));
    rd.write_text("thickness_points.csv", points_csv);
    const int step = std::max(1, st.width() / 256);
    plot_map(rd, "g_rev0", ref.g_rev, step, "g_S,REV^0 (Eq. 2b)", "g_S", st.pixel_size_m);
    if (!last_eps.empty())
        plot_map(rd, "eps_vol_last", last_eps, step, "volumetric strain, last frame (Eq. 9)",
                 "eps_vol", st.pixel_size_m);
    Summary sum;
    sum.program("mush-analyze xip");
    sum.config(o.to_json());
    sum.set("g_S0", ref.g_S);
    sum.set("L_alloy0_m", ref.L_alloy);
    sum.set("L_S_min0_m", ref.L_S_min);
    sum.set("flagged_pixels_frame0", ref.flagged);
    sum.set("rev_px", s.rev());
    sum.set("ball_radius_px", s.ball_radius());
    sum.set("frames", st.size());
    sum.wall_time("xip", wall_seconds() - t0);
    sum.write(rd);
    std::printf("XIP of %zu frame(s) of %s: g_S^0 = %.4f, L_alloy^0 = %.1f um, REV %d px, ball "
                "%.0f px, %zu pixels flagged in frame 0, %.2f s\nwrote %s/ (xip.h5 + xip.xmf, "
                "thickness_points.csv, g_rev0.png, summary.json, log.txt)\n",
                st.size(), pos[0].c_str(), ref.g_S, ref.L_alloy * 1e6, s.rev(), s.ball_radius(),
                ref.flagged, wall_seconds() - t0, o.get_text("out").c_str());
    return 0;
}

} // namespace

void register_xip_command(SubcommandTable& t) {
    t.add({"xip", "X-ray intensity processing: solid fraction, thickness, volumetric strain",
           run_xip});
}

} // namespace mush::analysis::cli

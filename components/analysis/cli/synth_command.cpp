// mush-analyze synth SNAPSHOT.h5 [SNAPSHOT.h5 ...] [--mode radiograph|speckle] [--out DIR]
// Radiographs (Eq. 1 + detector) or DIC speckle images of DEM grain states.
#include "cli/subcommand.hpp"
#include "common/error.hpp"
#include "common/run_directory.hpp"
#include "image/hdf5_stack.hpp"
#include "synth/detector.hpp"
#include "synth/radiograph.hpp"
#include "synth/speckle.hpp"
#include "tiff/tiff_io.hpp"

#include <cmath>
#include <cstdio>

namespace mush::analysis::cli {
namespace {

int run_synth(int argc, char** argv) {
    std::vector<char*> rest;
    auto snaps = split_positionals(argc, argv, rest);
    Options o("mush-analyze synth",
              "mush-analyze synth SNAPSHOT.h5 [SNAPSHOT.h5 ...] [--mode radiograph|speckle] "
              "[--out DIR]\nRenders DEM grain states (/circles/position [m,2] m, /circles/radius "
              "[m] m) as synchrotron radiographs (Eq. 1 with detector effects) or as the "
              "paper's random-grey speckle for DIC. One frame per snapshot.");
    o.text("mode", "radiograph", "what to render", {"radiograph", "speckle"});
    o.text("out", "synth_run", "run directory");
    o.integer("image.width", 2048, "px", "detector columns", 8, 65536);
    o.integer("image.height", 2048, "px", "detector rows", 8, 65536);
    o.real("image.pixel_size", 2.5e-6, "m", "pixel size (Table 1)", 0, 1, true);
    o.real("image.origin_x", 0, "m", "x of the left edge of the field of view");
    o.real("image.origin_y", 0, "m", "y of the bottom edge of the field of view");
    o.integer("image.supersample", 4, "1", "sub-samples per pixel side on grain edges", 1, 16);
    o.text("sample.grain_shape", "column", "3D shape a 2D grain stands for",
           {"column", "sphere"});
    o.real("sample.thickness", 180e-6, "m", "alloy thickness L_alloy", 0, 1, true);
    o.real("sample.mu_liquid", 4910, "1/m", "X-ray absorption of the liquid mu_L (Table 1)", 0);
    o.real("sample.mu_solid", 2130, "1/m", "X-ray absorption of the solid mu_S (Table 1)", 0);
    o.real("sample.mu_cell", 2400, "1/m", "absorption of the Al2O3 windows", 0);
    o.real("sample.cell_thickness", 300e-6, "m", "both windows together", 0);
    o.integer("sample.window_only_rows", 0, "px", "top rows without alloy (dose region)", 0);
    o.real("beam.incident_counts", 30000, "counts", "I_0 per pixel per exposure", 0, 1e9, true);
    o.real("beam.energy", 16e3 * 1.602176634e-19, "J", "photon energy (metadata; 16 keV)", 0);
    o.real("beam.exposure", 1.0, "s", "exposure time per frame (metadata)", 0);
    o.real("detector.blur_sigma", 0, "px", "Gaussian blur (scintillator, optics)", 0, 100);
    o.flag("detector.poisson", false, "photon noise");
    o.real("detector.read_noise", 0, "counts", "Gaussian read noise RMS", 0);
    o.real("detector.dark_counts", 0, "counts", "dark current offset", 0);
    o.real("detector.flat_amplitude", 0, "1", "relative amplitude of the flat-field pattern", 0,
           0.9);
    o.real("detector.dose_drift", 0, "1", "relative dose change per frame", -0.5, 0.5);
    o.integer("detector.seed", 1, "1", "noise seed", 0);
    o.real("speckle.grey_min", 60, "grey", "darkest grain", 0, 65535);
    o.real("speckle.grey_max", 250, "grey", "brightest grain", 0, 65535);
    o.real("speckle.background", 20, "grey", "liquid grey level", 0, 65535);
    o.real("random.fraction", 0, "1",
           "if > 0 and no snapshot is given: random non-overlapping disks to this area fraction",
           0, 0.6);
    o.real("random.diameter", 130e-6, "m", "mean grain diameter of the random state", 0, 1, true);
    o.integer("random.frames", 1, "1", "frames of the random state", 1, 10000);
    o.real("random.shift_x", 0, "m", "rigid shift of the random grains per frame along x");
    o.real("random.shift_y", 0, "m", "rigid shift of the random grains per frame along y");
    o.integer("random.seed", 1, "1", "seed of the random state", 0);
    if (!parse_options(o, rest))
        return 0;
    if (snaps.empty() && o.get_real("random.fraction") > 0) {
        // A random grain state, written in the DEM snapshot schema and rendered like one.
        const double px = o.get_real("image.pixel_size");
        const double W = o.get_integer("image.width") * px, H = o.get_integer("image.height") * px;
        const double r = o.get_real("random.diameter") / 2;
        GrainState g = random_disks(W + 8 * r, H + 8 * r, r, 0.2, o.get_real("random.fraction"),
                                    static_cast<uint64_t>(o.get_integer("random.seed")));
        for (size_t k = 0; k < g.size(); ++k) {
            g.x[k] += o.get_real("image.origin_x") - 4 * r;
            g.y[k] += o.get_real("image.origin_y") - 4 * r;
        }
        RunDirectory pre(o.get_text("out"));
        for (long k = 0; k < o.get_integer("random.frames"); ++k) {
            const double sx = o.get_real("random.shift_x") * k, sy = o.get_real("random.shift_y") * k;
            GrainState gk = displaced(g, [&](double, double, double& dx, double& dy) {
                dx = sx;
                dy = sy;
            });
            gk.time_s = double(k);
            char name[32];
            std::snprintf(name, sizeof name, "grains_%04ld.h5", k);
            write_grain_snapshot(pre.file(name), gk);
            snaps.push_back(pre.file(name).string());
        }
    }
    if (snaps.empty())
        throw InputError("synth needs at least one DEM snapshot (HDF5 with /circles) or "
                         "--random.fraction > 0");
    const double t0 = wall_seconds();
    ImagingGeometry geo;
    geo.width = static_cast<int>(o.get_integer("image.width"));
    geo.height = static_cast<int>(o.get_integer("image.height"));
    geo.pixel_size_m = o.get_real("image.pixel_size");
    geo.origin_x_m = o.get_real("image.origin_x");
    geo.origin_y_m = o.get_real("image.origin_y");
    geo.supersample = static_cast<int>(o.get_integer("image.supersample"));
    SampleModel sm;
    sm.shape = parse_grain_shape(o.get_text("sample.grain_shape"));
    sm.thickness_m = o.get_real("sample.thickness");
    sm.mu_liquid_per_m = o.get_real("sample.mu_liquid");
    sm.mu_solid_per_m = o.get_real("sample.mu_solid");
    sm.mu_cell_per_m = o.get_real("sample.mu_cell");
    sm.cell_thickness_m = o.get_real("sample.cell_thickness");
    sm.window_only_rows = static_cast<int>(o.get_integer("sample.window_only_rows"));
    sm.incident_counts = o.get_real("beam.incident_counts");
    DetectorModel det;
    det.blur_sigma_px = o.get_real("detector.blur_sigma");
    det.poisson = o.get_flag("detector.poisson");
    det.read_noise_counts = o.get_real("detector.read_noise");
    det.dark_counts = o.get_real("detector.dark_counts");
    det.flat_amplitude = o.get_real("detector.flat_amplitude");
    det.dose_drift_per_frame = o.get_real("detector.dose_drift");
    det.seed = static_cast<uint64_t>(o.get_integer("detector.seed"));
    SpeckleSettings sp;
    sp.grey_min = static_cast<float>(o.get_real("speckle.grey_min"));
    sp.grey_max = static_cast<float>(o.get_real("speckle.grey_max"));
    sp.background = static_cast<float>(o.get_real("speckle.background"));
    sp.seed = det.seed;
    const bool speckle = o.get_text("mode") == "speckle";

    RunDirectory rd(o.get_text("out"));
    ImageStack st;
    st.pixel_size_m = geo.pixel_size_m;
    st.metadata = {{"source", "mush-analyze synth"},
                   {"mode", o.get_text("mode")},
                   {"grain_shape", o.get_text("sample.grain_shape")},
                   {"energy_J", o.get_real("beam.energy")},
                   {"exposure_time_s", o.get_real("beam.exposure")},
                   {"incident_counts", sm.incident_counts},
                   {"x_pixel_size_m", geo.pixel_size_m},
                   {"y_pixel_size_m", geo.pixel_size_m},
                   {"sample_thickness_m", sm.thickness_m},
                   {"mu_liquid_per_m", sm.mu_liquid_per_m},
                   {"mu_solid_per_m", sm.mu_solid_per_m},
                   {"dark_counts", det.dark_counts},
                   {"blur_sigma_px", det.blur_sigma_px}};
    for (size_t k = 0; k < snaps.size(); ++k) {
        const GrainState g = read_dem_snapshot(snaps[k]);
        Image im;
        if (speckle) {
            im = render_speckle(g, geo, sp);
        } else {
            const Image ls = solid_path_length(g, geo, sm);
            im = expose(transmitted_intensity(ls, sm), det, static_cast<int>(k));
        }
        st.push(std::move(im), FrameInfo{g.time_s, snaps[k]});
        rd.log().line("frame " + std::to_string(k) + ": " + snaps[k] + ", " +
                      std::to_string(g.size()) + " grains, t = " + std::to_string(g.time_s) +
                      " s");
    }
    const int bits = speckle ? 8 : 16;
    const size_t clamped = write_tiff(rd.file("images.tif"), st, bits);
    write_h5_stack(rd.file("images.h5"), st, 16);
    if (!speckle) {
        ImageStack ref;
        ref.pixel_size_m = geo.pixel_size_m;
        ref.push(dark_image(geo.width, geo.height, det, 0), FrameInfo{0, "dark"});
        write_tiff(rd.file("dark.tif"), ref, 16);
        ref.frames[0] = open_beam_image(geo.width, geo.height, sm.incident_counts, det, 0);
        ref.info[0].label = "open beam";
        write_tiff(rd.file("open_beam.tif"), ref, 16);
    }
    Summary sum;
    sum.program("mush-analyze synth");
    sum.config(o.to_json());
    sum.set("frames", st.size());
    sum.set("clamped_pixels", clamped);
    sum.set("width_px", geo.width);
    sum.set("height_px", geo.height);
    sum.wall_time("synth", wall_seconds() - t0);
    sum.write(rd);
    std::printf("rendered %zu %s frame(s) of %dx%d px (%s grains) in %.2f s\nwrote %s/ "
                "(images.tif %d-bit, images.h5 + images.xmf%s, summary.json, log.txt)\n",
                st.size(), speckle ? "speckle" : "radiograph", geo.width, geo.height,
                o.get_text("sample.grain_shape").c_str(), wall_seconds() - t0,
                o.get_text("out").c_str(), bits, speckle ? "" : ", dark.tif, open_beam.tif");
    if (clamped)
        std::printf("warning: %zu pixels clamped to the %d-bit range\n", clamped, bits);
    return 0;
}

} // namespace

void register_synth_command(SubcommandTable& t) {
    t.add({"synth", "radiographs (Eq. 1 + detector) or DIC speckle from DEM snapshots", run_synth});
}

} // namespace mush::analysis::cli

// `mush synth-experiment --truth FILE.ini --out DIR`: a synthetic grain-liquid experiment. Runs
// the coupled model with what the truth file's [truth] section switches on (on one assembly,
// `truth.seed`), renders its radiographs with the detector (blur, photon and read noise, dark
// current, flat field; sample drift and dose decay when the truth says so), and writes an
// experiment directory that declares only what a real one would: experiment.ini (alloy,
// sample and plate geometry, plate speed, pixel size, field of view, frame interval, mu_L, mu_S,
// mean grain size, solid fraction), radiographs.tif (16-bit, one page per frame), dark.tif and
// open_beam.tif. Nothing in it names the effects or their values.
#include "common/error.hpp"
#include "common/run_directory.hpp"
#include "grain_liquid/grain_liquid_model.hpp"
#include "tiff/tiff_io.hpp"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <sstream>

namespace mush::diagnose::grain_liquid {

namespace fs = std::filesystem;

namespace {
std::string num(double v) {
    char b[40];
    std::snprintf(b, sizeof b, "%.9g", v);
    return b;
}
} // namespace

int synth_experiment_command(const std::vector<std::string>& args) {
    Options o("mush synth-experiment",
              "mush synth-experiment --truth FILE.ini --out DIR [--section.key=value ...]\n"
              "Runs the coupled model with the effects the truth file switches on, renders "
              "radiographs with detector effects and writes an experiment directory for `mush "
              "diagnose` that declares only what a real experiment would.");
    o.text("truth", "", "truth INI (its [truth] section says which effects are on)");
    o.text("out", "", "experiment directory to write");
    analysis::declare_experiment_options(o, true);
    declare_setup_options(o);
    o.integer("truth.seed", 21, "1", "generation seed of the experiment's assembly", 0);
    o.integer("truth.noise_seed", 77, "1", "detector noise seed", 0);
    o.real("truth.gravity", 0, "m/s^2", "gravity with buoyancy (0: off)", 0, 1e3);
    o.flag("truth.side_wall", false, "a rigid wall at the sample's left edge");
    o.real("truth.hele_shaw_gap", 0, "m", "cell gap of the Hele-Shaw wall friction (0: off)", 0,
           1);
    o.real("truth.window_friction", 0, "Pa s/m", "grain-window friction c (0: off)", 0);
    o.real("truth.plate_tilt", 0, "rad",
           "push-plate face tilt, positive: right end higher (0: off)", -0.39, 0.39);
    o.real("truth.friction", 0.05, "1", "grain sliding friction dem.friction", 0, 10);
    o.real("truth.drift_x", 0, "m/frame", "sample drift along x per frame");
    o.real("truth.drift_y", 0, "m/frame", "sample drift along y per frame");
    o.real("truth.dose_decay", 0, "1", "relative dose change per frame (-0.002: 0.2% decay)",
           -0.5, 0.5);
    o.real("truth.magnification_drift", 0, "1",
           "relative magnification change per frame (sample-detector distance drift; no "
           "candidate models it)", -0.1, 0.1);
    o.text("truth.extra", "",
           "further `mush run` overrides for the experiment only (an effect outside the "
           "library, e.g. --dem.rolling=2), space-separated");
    o.integer("fov.width_px", 140, "px", "detector columns", 16, 8192);
    o.integer("fov.height_px", 180, "px", "detector rows", 16, 8192);
    o.real("fov.plate_below", 1e-4, "m", "field of view below the plate's top face at frame 0",
           0, 1);
    o.integer("fov.frames", 6, "1", "frames including frame 0", 2, 1000);
    // --truth and --out take "--key value" or "--key=value"; the rest are overrides.
    std::vector<std::string> rest;
    for (size_t i = 0; i < args.size(); ++i) {
        const std::string& a = args[i];
        if (a == "--help" || a == "-h") {
            std::cout << o.help();
            return 0;
        }
        if ((a == "--truth" || a == "--out") && i + 1 < args.size()) {
            rest.push_back(a + "=" + args[++i]);
            continue;
        }
        rest.push_back(a);
    }
    for (const auto& a : rest)
        if (a.rfind("--truth=", 0) == 0)
            o.parse_file(a.substr(8));
    o.parse_args(rest); // the command line wins over the file
    if (o.get_text("out").empty())
        throw InputError("synth-experiment: --out DIR is required");
    if (o.source("plate.x_max") == "default")
        o.set("plate.x_max", "1", "synth-experiment (placeholder until the plate is known)");
    const double t0 = wall_seconds();
    Setup s = make_setup(o);
    Frames f;
    f.decl = analysis::experiment_declaration(o);
    f.width_px = int(o.get_integer("fov.width_px"));
    f.height_px = int(o.get_integer("fov.height_px"));
    f.frames = int(o.get_integer("fov.frames"));
    Knobs k;
    k.friction = o.get_real("truth.friction");
    k.gravity = o.get_real("truth.gravity");
    k.side_wall = o.get_flag("truth.side_wall");
    k.hele_shaw_gap = o.get_real("truth.hele_shaw_gap");
    k.window_friction = o.get_real("truth.window_friction");
    k.plate_tilt = o.get_real("truth.plate_tilt");
    k.drift_x = o.get_real("truth.drift_x");
    k.drift_y = o.get_real("truth.drift_y");
    k.dose_decay = o.get_real("truth.dose_decay");
    k.magnification_drift = o.get_real("truth.magnification_drift");
    k.extra_overrides = o.get_text("truth.extra");
    const long seed = o.get_integer("truth.seed");
    bool reused = false;
    const fs::path run = coupled_run(s, f, k, seed, &reused);
    // The field of view: centred on the plate, `plate_below` of it below the plate's face.
    const PlateGeometry pg = run_plate(s, f, run);
    const double W = f.width_px * f.decl.pixel_size_m;
    f.decl.plate_x_min_m = 0.5 * W - 0.5 * (pg.x_max - pg.x_min);
    f.decl.plate_x_max_m = 0.5 * W + 0.5 * (pg.x_max - pg.x_min);
    f.decl.plate_y_m = o.get_real("fov.plate_below");
    const Rendered r = render_run(s, f, run, k, uint64_t(o.get_integer("truth.noise_seed")));

    const fs::path out = o.get_text("out");
    fs::create_directories(out);
    analysis::ImageStack st = r.raw;
    st.metadata = {{"source", "radiography"},
                   {"x_pixel_size_m", f.decl.pixel_size_m},
                   {"y_pixel_size_m", f.decl.pixel_size_m},
                   {"frame_interval_s", f.decl.frame_interval_s}};
    for (size_t i = 0; i < st.info.size(); ++i)
        st.info[i].label = "frame " + std::to_string(i);
    analysis::write_tiff(out / "radiographs.tif", st, 16);
    analysis::write_tiff(out / "dark.tif", r.dark, 16, f.decl.pixel_size_m);
    analysis::write_tiff(out / "open_beam.tif", r.open_beam, 16, f.decl.pixel_size_m);
    const SampleExtent ext = sample_extent(run);
    std::ostringstream ini;
    ini << "# A grain-liquid radiography experiment (written by mush synth-experiment).\n"
        << "# Run: mush diagnose --experiment " << out.string() << " --out DIR\n"
        << "[experiment]\nkind = grain_liquid\n"
        << "description = " << o.get_text("experiment.description") << "\n"
        << "alloy = " << o.get_text("experiment.alloy") << "\n"
        << "pixel_size = " << num(f.decl.pixel_size_m) << "\n"
        << "frame_interval = " << num(f.decl.frame_interval_s) << "\n"
        << "window_only_rows = " << f.decl.window_only_rows << "\n"
        << "stack = radiographs.tif\ndark = dark.tif\nopen_beam = open_beam.tif\n\n"
        << "[sample]\nwidth = " << num(ext.width()) << "\nheight = " << num(ext.height())
        << "\nthickness = " << num(f.decl.sample_thickness_m)
        << "\nmean_grain_size = " << num(f.decl.mean_grain_size_m)
        << "\nsolid_fraction = " << num(f.decl.solid_fraction)
        << "\nmu_liquid = " << num(f.decl.mu_liquid_per_m)
        << "\nmu_solid = " << num(f.decl.mu_solid_per_m) << "\n\n"
        << "[plate]\n# in the field of view: x from its left edge, y up from its bottom edge\n"
        << "x_min = " << num(f.decl.plate_x_min_m) << "\nx_max = " << num(f.decl.plate_x_max_m)
        << "\ny = " << num(f.decl.plate_y_m) << "\nspeed = " << num(f.decl.plate_speed_m_per_s)
        << "\n";
    const analysis::FiducialMarkers& fm = f.decl.fiducials;
    if (!fm.empty()) {
        // Where the markers stand in frame 0, as a user reads them off the first radiograph.
        auto list = [](const std::vector<double>& v) {
            std::string t;
            for (double x : v)
                t += (t.empty() ? "" : ", ") + num(x);
            return t;
        };
        ini << "\n[fiducials]\n# markers on the cell window, in frame 0's field of view\nx = "
            << list(fm.x_m) << "\ny = " << list(fm.y_m) << "\nradius = " << num(fm.radius_m)
            << "\n";
    }
    write_file_atomic(out / "experiment.ini", ini.str());
    std::printf("synth-experiment: %d frames of %d x %d px from %s (%s, %.1f s)\nwrote %s/ "
                "(experiment.ini, radiographs.tif, dark.tif, open_beam.tif)\n",
                f.frames, f.width_px, f.height_px, run.c_str(),
                reused ? "reused" : "run", wall_seconds() - t0, out.c_str());
    return 0;
}

} // namespace mush::diagnose::grain_liquid

#include "grain_liquid/setup.hpp"

#include "common/error.hpp"
#include "common/ini_text.hpp"
#include "common/text.hpp"

#include <algorithm>
#include <cstdlib>
#include <fstream>
#include <sstream>

namespace mush::diagnose::grain_liquid {

namespace fs = std::filesystem;

namespace {

// A comma-separated list of generation seeds (non-negative integers).
std::vector<long> seed_list(const Options& o, const std::string& key) {
    std::vector<long> out;
    for (const auto& t : split_list(o.get_text(key))) {
        size_t used = 0;
        long v = -1;
        try {
            v = std::stol(t, &used);
        } catch (const std::exception&) {
            used = 0;
        }
        if (used != t.size() || v < 0)
            throw InputError(key + ": '" + t + "' in '" + o.get_text(key) +
                             "' is not a generation seed (a non-negative integer)");
        out.push_back(v);
    }
    return out;
}

} // namespace

fs::path default_bin_dir() {
    if (const char* d = std::getenv("MUSH_BIN_DIR"))
        return d;
    return MUSH_GRAIN_LIQUID_BIN_DIR;
}

void declare_setup_options(Options& o) {
    o.text("grain_liquid.workflow", MUSH_GRAIN_LIQUID_WORKFLOW,
           "`mush run` workflow every ensemble member runs (stages generate, shear); its "
           "[lbm] rho0, viscosity, thickness and [dem] thickness are the liquid and cell");
    o.text("grain_liquid.seeds", "11,12,13",
           "generation seeds of the ensemble (one assembly each; at least 3)");
    o.text("grain_liquid.noise_seeds", "14,15,16,17,18",
           "generation seeds of the assemblies run at the base configuration only, for the "
           "noise floor with `seeds` (empty: the floor is the spread of `seeds` alone)");
    o.integer("grain_liquid.jobs", 2, "1",
              "ensemble members run at once (a batch's last member, alone in its round, joins the "
              "round before)",
              1, 64);
    o.text("grain_liquid.cache", "mush-grain-liquid-cache",
           "folder of the member runs, reused by fingerprint");
    o.text("grain_liquid.bin_dir", "", "folder holding `mush` (empty: $MUSH_BIN_DIR or the build)");
    o.integer("grain_liquid.bins", 8, "1", "points per profile", 2, 100);
    o.text("grain_liquid.candidates",
           "gravity_buoyancy,side_wall,hele_shaw,window_friction",
           "candidate effects, comma-separated (also: sample_drift, which without a fixed "
           "feature in the field of view cannot be told from a rigid motion of the pack; "
           "plate_tilt, which in the displacement fields looks like a side wall: with it in "
           "the list the side-wall fixture was put down to a tilt of -0.1 rad)");
    o.real("grain_liquid.friction", 0.05, "1",
           "base parameter: grain sliding friction dem.friction, start value", 0, 10);
    o.real("grain_liquid.friction_step", 0.05, "1", "its finite-difference step", 0, 10, true);
    o.real("grain_liquid.min_film_thickness", 1e-6, "m",
           "thinnest lubricating liquid film between a grain and a window (the roughness of "
           "both): bounds window_friction c = 2 mu_L / h_f from above",
           0, 1, true);
    o.real("render.mu_cell", 2400, "1/m", "absorption of the cell windows", 0);
    o.real("render.cell_thickness", 300e-6, "m", "both windows together", 0);
    o.real("render.incident_counts", 30000, "counts", "I_0 per pixel per exposure", 0, 1e9, true);
    o.real("render.blur_sigma", 1.0, "px", "detector blur", 0, 100);
    o.flag("render.poisson", true, "photon noise");
    o.real("render.read_noise", 5, "counts", "read noise RMS", 0);
    o.real("render.dark_counts", 200, "counts", "dark current", 0);
    o.real("render.flat_amplitude", 0.03, "1", "flat-field pattern amplitude", 0, 0.9);
    o.integer("render.supersample", 2, "1", "sub-samples per pixel side on grain edges", 1, 16);
}

Setup make_setup(const Options& o) {
    Setup s;
    s.workflow = o.get_text("grain_liquid.workflow");
    std::ifstream in(s.workflow);
    if (!in)
        throw InputError("grain_liquid.workflow: cannot read '" + s.workflow.string() + "'");
    std::stringstream ss;
    ss << in.rdbuf();
    s.workflow_text = ss.str();
    s.seeds = seed_list(o, "grain_liquid.seeds");
    if (s.seeds.size() < 3)
        throw InputError("grain_liquid.seeds: an ensemble needs at least 3 seeds, got '" +
                         o.get_text("grain_liquid.seeds") + "'");
    s.noise_seeds = seed_list(o, "grain_liquid.noise_seeds");
    for (long n : s.noise_seeds)
        if (std::count(s.seeds.begin(), s.seeds.end(), n) +
                std::count(s.noise_seeds.begin(), s.noise_seeds.end(), n) >
            1)
            throw InputError("grain_liquid.noise_seeds: seed " + std::to_string(n) +
                             " appears twice in grain_liquid.seeds and noise_seeds ('" +
                             o.get_text("grain_liquid.seeds") + "', '" +
                             o.get_text("grain_liquid.noise_seeds") +
                             "'); every assembly of the noise floor must be another one");
    s.jobs = int(o.get_integer("grain_liquid.jobs"));
    s.cache = fs::absolute(o.get_text("grain_liquid.cache"));
    s.bin_dir = o.get_text("grain_liquid.bin_dir").empty()
                    ? default_bin_dir()
                    : fs::path(o.get_text("grain_liquid.bin_dir"));
    s.bins = int(o.get_integer("grain_liquid.bins"));
    s.candidates = split_list(o.get_text("grain_liquid.candidates"));
    s.friction_start = o.get_real("grain_liquid.friction");
    s.friction_step = o.get_real("grain_liquid.friction_step");
    s.min_film_thickness = o.get_real("grain_liquid.min_film_thickness");
    s.liquid_density = ini_number(s.workflow_text, "lbm", "rho0", 2787);
    s.viscosity = ini_number(s.workflow_text, "lbm", "viscosity", 1.7e-3);
    s.cell_thickness = ini_number(s.workflow_text, "lbm", "thickness", 180e-6);
    s.dem_thickness = ini_number(s.workflow_text, "dem", "thickness", 1.0);
    s.coupling_dt = ini_number(s.workflow_text, "coupling", "dt", 6.66e-4);
    s.n_sub = int(ini_number(s.workflow_text, "coupling", "n_sub", 10));
    s.sample.mu_cell_per_m = o.get_real("render.mu_cell");
    s.sample.cell_thickness_m = o.get_real("render.cell_thickness");
    s.sample.incident_counts = o.get_real("render.incident_counts");
    s.detector.blur_sigma_px = o.get_real("render.blur_sigma");
    s.detector.poisson = o.get_flag("render.poisson");
    s.detector.read_noise_counts = o.get_real("render.read_noise");
    s.detector.dark_counts = o.get_real("render.dark_counts");
    s.detector.flat_amplitude = o.get_real("render.flat_amplitude");
    s.supersample = int(o.get_integer("render.supersample"));
    return s;
}

} // namespace mush::diagnose::grain_liquid

// mush-couple: starts the DEM and LBM executables as separate processes and couples them through
// shared-memory HDF5 channels (see docs/coupling.md).
#include "common/error.hpp"
#include "common/options.hpp"
#include "common/run_directory.hpp"
#include "coupled_run.hpp"
#include "ini_split.hpp"
#include "omp_wait.hpp"
#include "replay.hpp"

#include <fstream>
#include <map>
#include <sstream>

#include <cstdlib>
#include <filesystem>
#include <omp.h>
#include <unistd.h>

namespace fs = std::filesystem;
using namespace mush;

namespace {

void declare(Options& o) {
    o.text("components.dem", "mush-dem",
           "executable playing the DEM role (name beside mush-couple, on PATH, or a path)");
    o.text("components.lbm", "mush-lbm", "executable playing the LBM role");
    o.integer("coupling.steps", 10, "1", "coupling steps (one LBM step each)", 1, 1000000000);
    o.integer("coupling.n_sub", 100, "1", "DEM steps per coupling step (the paper: 100)", 1,
              1000000);
    o.real("coupling.dt", 6.66e-4, "s", "coupling (LBM) timestep; the DEM step is dt / n_sub", 0, 1,
           true);
    o.text("coupling.scheme", "serial",
           "serial: the DEM takes step k with the liquid's forces of step k (the paper's order, "
           "one solver at a time); parallel: with those of step k - 1, both solvers at once "
           "(each on one OpenMP thread unless OMP_NUM_THREADS or --dem:threads / --lbm:threads "
           "say otherwise)",
           {"serial", "parallel"});
    o.real("coupling.hydrodynamic_radius", 0.8, "1",
           "factor on grain radii seen by the liquid (the paper: 0.8)", 0, 1, true);
    o.flag("coupling.solid_zone_outside_membrane", true,
           "nodes outside the membrane polygon are a no-flow solid zone");
    o.flag("coupling.solid_zone_moves", false,
           "the solid zone's rim moves with the nearest membrane grain (moving bounce-back), so "
           "the liquid can move with the sample (off: at rest, the paper's)");
    o.flag("coupling.walls_as_nodes", true,
           "DEM walls become bounce-back nodes (off: walls the liquid passes, e.g. a permeable "
           "loading plate)");
    o.real("coupling.timeout_s", 10.0, "s", "a component silent this long is reported as hung", 0.1,
           86400);
    o.real("coupling.startup_timeout_s", 3600.0, "s",
           "patience for the DEM's first state (it may generate its sample first)", 0.1, 1e7);
    o.integer("coupling.capacity_mib", 64, "MiB", "capacity of each shared-memory channel", 1,
              16384);
    o.integer("lattice.nx", 64, "1", "lattice nodes along x", 2, 100000);
    o.integer("lattice.ny", 64, "1", "lattice nodes along y", 2, 100000);
    o.real("lattice.dx", 40e-6, "m", "lattice spacing (the paper: 40 um)", 0, 1, true);
    o.real("lattice.origin_x", 0.0, "m",
           "x of the lattice domain's lower-left corner in the DEM frame (nodes at cell centres)");
    o.real("lattice.origin_y", 0.0, "m",
           "y of the lattice domain's lower-left corner in the DEM frame");
    o.integer("coupling.checkpoint_every", 0, "1",
              "coupling steps between coordinated checkpoints (0: none)", 0, 1000000000);
    o.text("out", "runs/coupled", "run directory");
    o.text("restart", "", "resume the run in this directory from its last consistent checkpoint");
    o.text("record", "", "keep every exchanged buffer as .h5 files in this directory");
    o.text("dump-exchange", "", "keep the last buffer of each channel as .h5 in this directory");
}

std::string resolve(const std::string& exe) {
    if (exe.find('/') != std::string::npos)
        return exe;
    char buf[4096];
    ssize_t n = ::readlink("/proc/self/exe", buf, sizeof buf - 1);
    if (n > 0) {
        buf[n] = '\0';
        fs::path beside = fs::path(buf).parent_path() / exe;
        if (::access(beside.c_str(), X_OK) == 0)
            return beside.string();
    }
    return exe; // left to PATH
}

int body(int argc, char** argv) {
    std::vector<std::string> args(argv + 1, argv + argc);
    Options opts("mush-couple",
                 "Couples a DEM and an LBM executable through shared-memory HDF5 channels.\n"
                 "Sections [dem...] and [lbm...] of the INI go to the components unchanged, and\n"
                 "[dem:S] / [lbm:S] go to them as their section [S]; --dem.key=value,\n"
                 "--dem:S.key=value (and lbm) on the command line likewise.");
    declare(opts);
    for (const auto& a : args)
        if (a == "--help" || a == "--version") {
            opts.parse(argc, argv);
            return 0;
        }
    // Replay: drive one component with a record's inputs and compare with its outputs.
    for (size_t i = 0; i < args.size(); ++i) {
        if (args[i] != "--replay")
            continue;
        std::string dir, role, exe;
        for (size_t k = 0; k < args.size(); ++k) {
            auto value = [&](const char* flag) {
                if (k + 1 >= args.size())
                    throw InputError(std::string(flag) + " needs a value");
                return args[++k];
            };
            if (args[k] == "--replay")
                dir = value("--replay");
            else if (args[k] == "--role")
                role = value("--role");
            else if (args[k] == "--exe")
                exe = value("--exe");
            else
                throw InputError("--replay takes --role dem|lbm and --exe X only, not '" + args[k] +
                                 "'");
        }
        std::ifstream in(fs::path(dir) / (role + ".args"));
        if (!in)
            throw InputError("'" + dir + "' is not a record of a coupled run for role '" + role +
                             "' (no " + role + ".args; record with --record DIR)");
        std::string line, recorded_exe;
        std::getline(in, recorded_exe);
        std::vector<std::string> cargs;
        while (std::getline(in, line))
            cargs.push_back(line);
        fs::path out = fs::path(dir) / ("replay-" + role);
        auto rep =
            coupler::replay(dir, role, exe.empty() ? recorded_exe : resolve(exe), cargs, out, 10.0);
        std::printf("replayed %ld coupling steps of the %s role (%s)\n", rep.steps, role.c_str(),
                    exe.empty() ? recorded_exe.c_str() : exe.c_str());
        std::printf("%-28s %14s %14s\n", "dataset", "max |diff|", "max |record|");
        for (const auto& d : rep.differences)
            std::printf("%-28s %14.6g %14.6g\n", d.dataset.c_str(), d.max_abs, d.max_recorded);
        std::printf("largest relative difference: %.3g\n", rep.max_relative());
        return 0;
    }
    std::vector<std::string> files, rest;
    std::string restart_dir;
    for (size_t i = 0; i < args.size(); ++i) {
        const std::string& a = args[i];
        const bool next_is_word = i + 1 < args.size() && args[i + 1].rfind("--", 0) != 0;
        if (a == "--restart" && next_is_word)
            restart_dir = args[++i];
        else if (a.rfind("--restart=", 0) == 0)
            restart_dir = a.substr(10);
        else if (a.rfind("--", 0) == 0 && a.find('=') == std::string::npos && next_is_word &&
                 opts.takes_value(a.substr(2)))
            rest.push_back(a + "=" + args[++i]); // `--record DIR`, as the options read it
        else if (a.rfind("--", 0) == 0)
            rest.push_back(a);
        else {
            // Anything else is an INI file: a directory or a missing path would be read as an
            // empty one (`--dem:x.key DIR` puts DIR here: a component's keys take '=')
            std::error_code ec;
            if (!fs::is_regular_file(a, ec))
                throw InputError("'" + a + "' is not an INI file (" +
                                 (fs::is_directory(a, ec) ? "a directory" : "no such file") +
                                 "); give a component's option as --dem.key=value or "
                                 "--lbm:section.key=value");
            files.push_back(a);
        }
    }
    long restart_step = -1;
    if (!restart_dir.empty()) {
        // The run directory holds everything: its coupler.ini, dem.ini, lbm.ini and checkpoints.
        if (!files.empty())
            throw InputError("--restart takes the run directory alone, not INI files");
        restart_step = coupler::latest_checkpoint(restart_dir);
        if (restart_step < 0)
            throw InputError("run directory '" + restart_dir +
                             "' has no consistent checkpoint "
                             "(checkpoints/latest.json); was coupling.checkpoint_every set?");
        files = {(fs::path(restart_dir) / "coupler.ini").string()};
        rest.push_back("--out=" + restart_dir);
    }
    coupler::SplitConfig split = coupler::split_config(files, rest, {"dem", "lbm"});
    if (!restart_dir.empty())
        for (const char* role : {"dem", "lbm"}) {
            // The run's own component files, already in the component's section names.
            std::ifstream in(fs::path(restart_dir) / (std::string(role) + ".ini"));
            if (!in)
                throw InputError("run directory '" + restart_dir + "' has no " + role + ".ini");
            std::stringstream text;
            text << in.rdbuf();
            split.per_role[role] = text.str();
        }
    opts.parse_text(split.own, files.empty() ? "(no file)" : files.front());
    opts.parse_args(split.own_args);

    RunDirectory rd(opts.get_text("out"));
    Summary summary;
    summary.program("mush-couple");
    if (restart_step < 0) {
        // The run keeps its whole input, command-line overrides folded in, so that --restart
        // (and a reader of the directory) sees exactly what ran.
        rd.write_text("coupler.ini", opts.to_ini());
        for (const char* role : {"dem", "lbm"}) {
            std::string text = split.per_role[role];
            for (const auto& o : split.role_overrides[role]) {
                auto eq = o.find('=');
                if (eq == std::string::npos)
                    throw InputError("override '" + o + "' needs the form --" + role +
                                     ".key=value");
                std::string key = o.substr(2, eq - 2);
                auto dot = key.rfind('.');
                if (dot == std::string::npos)
                    continue; // a command-line-only switch of the component
                text += "\n# from the command line\n[" + key.substr(0, dot) + "]\n" +
                        key.substr(dot + 1) + " = " + o.substr(eq + 1) + "\n";
            }
            rd.write_text(std::string(role) + ".ini", text);
        }
    }

    coupler::CoupledRunConfig cfg;
    cfg.lattice.nx = static_cast<size_t>(opts.get_integer("lattice.nx"));
    cfg.lattice.ny = static_cast<size_t>(opts.get_integer("lattice.ny"));
    cfg.lattice.dx = opts.get_real("lattice.dx");
    cfg.lattice.origin_x = opts.get_real("lattice.origin_x");
    cfg.lattice.origin_y = opts.get_real("lattice.origin_y");
    cfg.mapping.hydrodynamic_radius = opts.get_real("coupling.hydrodynamic_radius");
    cfg.mapping.solid_zone_outside_membrane = opts.get_flag("coupling.solid_zone_outside_membrane");
    cfg.mapping.solid_zone_moves = opts.get_flag("coupling.solid_zone_moves");
    cfg.mapping.walls_as_nodes = opts.get_flag("coupling.walls_as_nodes");
    cfg.steps = opts.get_integer("coupling.steps");
    cfg.timeout_s = opts.get_real("coupling.timeout_s");
    cfg.startup_timeout_s = opts.get_real("coupling.startup_timeout_s");
    cfg.capacity_bytes = static_cast<size_t>(opts.get_integer("coupling.capacity_mib")) << 20;
    cfg.record_dir = opts.get_text("record");
    cfg.dump_dir = opts.get_text("dump-exchange");
    cfg.checkpoint_every = opts.get_integer("coupling.checkpoint_every");
    cfg.restart_step = restart_step;
    cfg.parallel = opts.get_text("coupling.scheme") == "parallel";
    if (cfg.parallel && !std::getenv("OMP_NUM_THREADS")) {
        // Both solvers compute at once: one core each (and the coupler, which maps while the
        // DEM works, one thread), or their idle threads would spin on each other's cores.
        ::setenv("OMP_NUM_THREADS", "1", 1);
        omp_set_num_threads(1);
    }
    double dt = opts.get_real("coupling.dt");
    long n_sub = opts.get_integer("coupling.n_sub");
    // The coupler sets the components' steps and lattice, and a component's own key given on
    // the command line would win over it in that component alone: `--dem.dt=6.66e-6` ran the
    // DEM at a fifth of the liquid's time per coupling step, the plate 0.5 d in a "10 d" run,
    // without a word (a review). Refused, naming the coupler's key.
    const std::map<std::string, std::string> coupler_sets = {
        {"dem.dt", "coupling.dt / coupling.n_sub"},
        {"lbm.dt", "coupling.dt"},
        {"lbm.dx", "lattice.dx"},
        {"lbm.nx", "lattice.nx (or the fitted lattice)"},
        {"lbm.ny", "lattice.ny (or the fitted lattice)"}};
    for (const char* role : {"dem", "lbm"})
        for (const auto& o : split.role_overrides[role]) {
            const std::string key =
                o.substr(2, o.find('=') == std::string::npos ? std::string::npos : o.find('=') - 2);
            const auto it = coupler_sets.find(key);
            if (it != coupler_sets.end())
                throw InputError("--" + std::string(role) + ":" + key + " (" + o +
                                 "): in a coupled run " + key + " is set by the coupler from " +
                                 it->second +
                                 "; set that instead, so that both components "
                                 "keep one clock and one lattice");
        }
    char buf[64];
    cfg.dem.role = "dem";
    cfg.dem.executable = resolve(opts.get_text("components.dem"));
    cfg.dem.args = {(rd.path() / "dem.ini").string()};
    std::snprintf(buf, sizeof buf, "%.17g", dt / static_cast<double>(n_sub));
    cfg.dem.args.push_back(std::string("--dem.dt=") + buf);
    cfg.dem.args.push_back("--couple.substeps=" + std::to_string(n_sub));
    for (const auto& o : split.role_overrides["dem"]) // also folded into dem.ini on a fresh run
        cfg.dem.args.push_back(o);

    cfg.lbm.role = "lbm";
    cfg.lbm.executable = resolve(opts.get_text("components.lbm"));
    cfg.lbm.args = {(rd.path() / "lbm.ini").string()};
    std::snprintf(buf, sizeof buf, "%.17g", dt);
    cfg.lbm.args.push_back(std::string("--lbm.dt=") + buf);
    cfg.lbm.args.push_back("--lbm.nx=" + std::to_string(cfg.lattice.nx));
    cfg.lbm.args.push_back("--lbm.ny=" + std::to_string(cfg.lattice.ny));
    std::snprintf(buf, sizeof buf, "%.17g", cfg.lattice.dx);
    cfg.lbm.args.push_back(std::string("--lbm.dx=") + buf);
    for (const auto& o : split.role_overrides["lbm"])
        cfg.lbm.args.push_back(o);

    summary.config(opts.to_json());
    auto timings = coupler::run_coupled(cfg, rd, summary);
    summary.write(rd);
    rd.log().line("done in " + std::to_string(timings.total_s) + " s");
    std::printf("mush-couple: %ld coupling steps in %.2f s (mapping %.2f s, exchange %.2f s); "
                "results in %s\n",
                cfg.steps, timings.total_s, timings.mapping_s, timings.exchange_s,
                rd.path().c_str());
    return 0;
}

} // namespace

int main(int argc, char** argv) {
    mush::coupler::apply_default_omp_wait(argv);
    return mush::run_main("mush-couple", body, argc, argv);
}

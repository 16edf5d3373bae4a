#include "grain_liquid/member.hpp"
#include "grain_liquid/job_pool.hpp"

#include "common/error.hpp"
#include "common/h5io.hpp"
#include "common/run_directory.hpp"
#include "common/text.hpp"
#include "synth/detector.hpp"
#include "synth/fiducials.hpp"
#include "synth/geometry.hpp"
#include "synth/grain_state.hpp"
#include "synth/radiograph.hpp"

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <fcntl.h>
#include <functional>
#include <mutex>
#include <nlohmann/json.hpp>
#include <omp.h>
#include <spawn.h>
#include <sstream>
#include <sys/wait.h>
#include <thread>
#include <unistd.h>

extern char** environ;

namespace mush::diagnose::grain_liquid {

namespace fs = std::filesystem;
using analysis::Image;
using analysis::ImageStack;

namespace {

std::string num(double v) {
    char b[40];
    std::snprintf(b, sizeof b, "%.9g", v);
    return b;
}

long dem_steps_per_frame(const Setup& s, const Frames& f) {
    // A coupled DEM writes snapshots at coupling-step boundaries: whole coupling steps per frame.
    return s.n_sub * std::max(1L, std::lround(f.decl.frame_interval_s / s.coupling_dt));
}

// Runs argv with OMP_NUM_THREADS=1, stdout and stderr to `log`; returns the exit status.
int run_child(const std::vector<std::string>& argv_s, const fs::path& log) {
    std::vector<char*> argv;
    for (const auto& a : argv_s)
        argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    std::vector<std::string> env_s;
    for (char** e = environ; *e; ++e)
        if (std::string(*e).rfind("OMP_NUM_THREADS=", 0) != 0)
            env_s.push_back(*e);
    env_s.push_back("OMP_NUM_THREADS=1");
    std::vector<char*> envp;
    for (auto& e : env_s)
        envp.push_back(e.data());
    envp.push_back(nullptr);
    posix_spawn_file_actions_t fa;
    posix_spawn_file_actions_init(&fa);
    posix_spawn_file_actions_addopen(&fa, 1, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    posix_spawn_file_actions_adddup2(&fa, 1, 2);
    pid_t pid = -1;
    const int rc = ::posix_spawn(&pid, argv[0], &fa, nullptr, argv.data(), envp.data());
    posix_spawn_file_actions_destroy(&fa);
    if (rc != 0)
        throw RuntimeFailure("cannot start " + argv_s[0]);
    int status = 0;
    while (::waitpid(pid, &status, 0) < 0)
        if (errno != EINTR)
            throw RuntimeFailure("lost the child process " + argv_s[0]);
    return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

// The push plate of a run: the wall moving up in the first shear snapshot, moved back to frame 0.
PlateGeometry plate_of(const fs::path& snapshot, double speed, double elapsed_s) {
    h5::Handle h = h5::open_file(snapshot);
    std::vector<hsize_t> shape;
    const auto ends = h5::read<double>(h, "walls/endpoints", &shape, 2);
    const auto vel = h5::read<double>(h, "walls/velocity", nullptr, 2);
    for (size_t w = 0; w < shape[0]; ++w)
        if (vel[2 * w + 1] > 0) {
            PlateGeometry p;
            p.x_min = std::min(ends[4 * w], ends[4 * w + 2]);
            p.x_max = std::max(ends[4 * w], ends[4 * w + 2]);
            p.y0 = 0.5 * (ends[4 * w + 1] + ends[4 * w + 3]) - speed * elapsed_s;
            return p;
        }
    throw RuntimeFailure("'" + snapshot.string() + "' has no push plate (no wall moving up)");
}

fs::path snapshot_path(const fs::path& run, long step) {
    char name[64];
    std::snprintf(name, sizeof name, "snapshot_%09ld.h5", step);
    return run / "shear" / "dem" / name;
}

std::string observables_key(const Setup& s, const Frames& f, const Knobs& k, uint64_t noise) {
    std::ostringstream o;
    o << "drift " << num(k.drift_x) << " " << num(k.drift_y) << " dose " << num(k.dose_decay)
      << " magnification " << num(k.magnification_drift) << " noise " << noise << " bins " << s.bins
      << " fov " << f.width_px << "x" << f.height_px << " p " << num(f.decl.pixel_size_m)
      << " plate " << num(f.decl.plate_x_min_m) << " " << num(f.decl.plate_x_max_m) << " "
      << num(f.decl.plate_y_m) << " rows " << f.decl.window_only_rows << " d "
      << num(f.decl.mean_grain_size_m) << " mu " << num(f.decl.mu_liquid_per_m) << " "
      << num(f.decl.mu_solid_per_m) << " det " << num(s.detector.blur_sigma_px) << " "
      << s.detector.poisson << " " << num(s.detector.read_noise_counts) << " "
      << num(s.detector.dark_counts) << " " << num(s.detector.flat_amplitude) << " ss "
      << s.supersample
      // What else the rendering reads (the declared thickness and the cell's windows; left out
      // until pipeline 5, so another value reused images made with the default).
      << " L " << num(f.decl.sample_thickness_m) << " cell " << num(s.sample.mu_cell_per_m) << " "
      << num(s.sample.cell_thickness_m)
      // pipeline 4: eps_vol along Y from the plate's last position; pipeline 5: XIP's pixel
      // noise over 0.869, not 1.13 (the range tolerance widened; session 29). A change to the
      // imaging that moves the observables must bump it, or members cached before it are
      // compared with an experiment imaged after.
      << " I0 " << num(s.sample.incident_counts) << " pipeline 5";
    // Only when there are markers, so that the observables cached before markers existed
    // keep their keys.
    const analysis::FiducialMarkers& fm = f.decl.fiducials;
    if (!fm.empty()) {
        o << " fiducials 1 r " << num(fm.radius_m) << " a " << num(fm.attenuation);
        for (size_t i = 0; i < fm.x_m.size(); ++i)
            o << " " << num(fm.x_m[i]) << " " << num(fm.y_m[i]);
    }
    return o.str();
}

} // namespace

SampleExtent sample_extent(const fs::path& run) {
    const analysis::GrainState g0 = analysis::read_dem_snapshot(run / "generate" / "sample.h5");
    SampleExtent e{1e300, -1e300, 1e300, -1e300};
    for (size_t i = 0; i < g0.size(); ++i) {
        e.x_min = std::min(e.x_min, g0.x[i] - g0.r[i]);
        e.x_max = std::max(e.x_max, g0.x[i] + g0.r[i]);
        e.y_min = std::min(e.y_min, g0.y[i] - g0.r[i]);
        e.y_max = std::max(e.y_max, g0.y[i] + g0.r[i]);
    }
    return e;
}

PlateGeometry run_plate(const Setup& s, const Frames& f, const fs::path& run) {
    return plate_of(snapshot_path(run, dem_steps_per_frame(s, f)), f.decl.plate_speed_m_per_s,
                    f.decl.frame_interval_s);
}

std::vector<std::string> run_overrides(const Setup& s, const Frames& f, const Knobs& k, long seed) {
    const long per_frame = dem_steps_per_frame(s, f);
    const double travel_s = f.decl.frame_interval_s * (f.frames - 1);
    const long steps = long(std::ceil(travel_s / s.coupling_dt)) + 1;
    const double travel_d =
        f.decl.plate_speed_m_per_s * travel_s / f.decl.mean_grain_size_m;
    std::vector<std::string> o = {
        "--dem:sample.seed=" + std::to_string(seed),
        "--coupling.steps=" + std::to_string(steps),
        "--dem:output.snapshot_every=" + std::to_string(per_frame),
        "--dem:shear.plate_speed=" + num(f.decl.plate_speed_m_per_s),
        "--dem:shear.displacement=" + num(travel_d + 1),
        "--dem.friction=" + num(k.friction),
    };
    if (k.gravity != 0) {
        // The grains' mass carries the DEM's out-of-plane thickness (mass scaling,
        // docs/paper-cases.md); their buoyant weight is that of the real cell-thick grain:
        // (rho_S - rho_L) A t_cell g = (rho_S - rho_L) A t_DEM (g t_cell / t_DEM).
        o.push_back("--dem.gravity=" + num(k.gravity * s.cell_thickness / s.dem_thickness));
        o.push_back("--dem.liquid_density=" + num(s.liquid_density));
    }
    if (k.side_wall)
        o.push_back("--dem:generate.keep_left_wall=true");
    if (k.hele_shaw_gap > 0)
        o.push_back("--lbm.hele_shaw_gap=" + num(k.hele_shaw_gap));
    if (k.window_friction > 0)
        o.push_back("--dem.window_friction=" + num(k.window_friction));
    if (k.plate_tilt != 0)
        o.push_back("--dem:shear.plate_tilt=" + num(k.plate_tilt));
    std::istringstream extra(k.extra_overrides);
    for (std::string a; extra >> a;) {
        if (a.rfind("--", 0) != 0 || a.find('=') == std::string::npos)
            throw InputError("run overrides: '" + a + "' is not --section.key=value");
        o.push_back(a);
    }
    return o;
}

namespace {
// `mush run` of the setup's workflow with these overrides, in the cache under prefix_<fingerprint>.
fs::path cached_run(const Setup& s, const std::vector<std::string>& args, const std::string& prefix,
                    bool* reused) {
    std::string text = s.workflow_text;
    for (const auto& a : args)
        text += "\n" + a;
    const fs::path dir = s.cache / (prefix + "_" + fingerprint(text));
    const fs::path done = dir / "member_done.json";
    if (fs::exists(done)) {
        if (reused)
            *reused = true;
        return dir;
    }
    fs::create_directories(dir);
    const fs::path wf = dir / "workflow.ini";
    write_file_atomic(wf, s.workflow_text);
    std::vector<std::string> argv = {(s.bin_dir / "mush").string(), "run", wf.string(),
                                     "--out", dir.string()};
    argv.insert(argv.end(), args.begin(), args.end());
    const double t0 = wall_seconds();
    const int rc = run_child(argv, dir / "mush_run.txt");
    if (rc != 0)
        throw RuntimeFailure("grain_liquid: member run failed with status " + std::to_string(rc) +
                             "; see " + (dir / "mush_run.txt").string());
    write_file_atomic(done, nlohmann::json{{"argv", argv}, {"wall_s", wall_seconds() - t0}}.dump(1));
    if (reused)
        *reused = false;
    return dir;
}
} // namespace

fs::path coupled_run(const Setup& s, const Frames& f, const Knobs& k, long seed, bool* reused) {
    return cached_run(s, run_overrides(s, f, k, seed), "run", reused);
}

fs::path generated_sample(const Setup& s, long seed) {
    return cached_run(s, {"--workflow.stages=generate", "--dem:sample.seed=" + std::to_string(seed)},
                      "gen", nullptr);
}

Rendered render_run(const Setup& s, const Frames& f, const fs::path& run, const Knobs& k,
                    uint64_t noise_seed) {
    const long per_frame = dem_steps_per_frame(s, f);
    Rendered r;
    const PlateGeometry pg = plate_of(snapshot_path(run, per_frame), f.decl.plate_speed_m_per_s,
                                      f.decl.frame_interval_s);
    r.plate_x_min = pg.x_min;
    r.plate_x_max = pg.x_max;
    r.plate_y0 = pg.y0;
    // The field of view sits on the plate where the declaration says it is.
    r.origin_x = 0.5 * (pg.x_min + pg.x_max) - 0.5 * (f.decl.plate_x_min_m + f.decl.plate_x_max_m);
    r.origin_y = pg.y0 - f.decl.plate_y_m;
    analysis::ImagingGeometry geo;
    geo.width = f.width_px;
    geo.height = f.height_px;
    geo.pixel_size_m = f.decl.pixel_size_m;
    geo.origin_x_m = r.origin_x;
    geo.origin_y_m = r.origin_y;
    geo.supersample = s.supersample;
    analysis::SampleModel sm = s.sample;
    sm.thickness_m = f.decl.sample_thickness_m;
    sm.mu_liquid_per_m = f.decl.mu_liquid_per_m;
    sm.mu_solid_per_m = f.decl.mu_solid_per_m;
    sm.window_only_rows = f.decl.window_only_rows;
    analysis::DetectorModel det = s.detector;
    det.seed = noise_seed;
    det.dose_drift_per_frame = k.dose_decay;
    r.raw.pixel_size_m = geo.pixel_size_m;
    for (int fr = 0; fr < f.frames; ++fr) {
        const fs::path file = fr == 0 ? run / "generate" / "sample.h5"
                                      : snapshot_path(run, per_frame * fr);
        if (!fs::exists(file))
            throw RuntimeFailure("grain_liquid: run " + run.string() + " has no " +
                                 file.filename().string() + " (frame " + std::to_string(fr) + ")");
        const analysis::GrainState g = analysis::read_dem_snapshot(file);
        auto gk = analysis::drifted(geo, k.drift_x, k.drift_y, fr);
        if (k.magnification_drift != 0) {
            // The sample-detector distance drifts: the scene is magnified by (1 + m)^k about the
            // field of view's centre, i.e. each pixel sees (1 + m)^-k of its size.
            const double cx = gk.origin_x_m + 0.5 * gk.width * gk.pixel_size_m;
            const double cy = gk.origin_y_m + 0.5 * gk.height * gk.pixel_size_m;
            gk.pixel_size_m /= std::pow(1 + k.magnification_drift, fr);
            gk.origin_x_m = cx - 0.5 * gk.width * gk.pixel_size_m;
            gk.origin_y_m = cy - 0.5 * gk.height * gk.pixel_size_m;
        }
        const Image ls = analysis::solid_path_length(g, gk, sm);
        Image intensity = analysis::transmitted_intensity(ls, sm);
        // Markers on the window move with the cell when the stage drifts (`geo` is frame 0's).
        analysis::apply_fiducials(intensity, gk, geo, f.decl.fiducials);
        r.raw.push(analysis::expose(intensity, det, fr),
                   analysis::FrameInfo{f.decl.frame_interval_s * fr, file.filename().string()});
    }
    // The 16-bit detector: counts are integers in [0, 65535], as in the experiment's TIFFs.
    auto quantise = [](Image& im) {
        for (float& v : im.pixels)
            v = std::round(std::clamp(v, 0.0f, 65535.0f));
    };
    for (auto& im : r.raw.frames)
        quantise(im);
    r.dark = analysis::dark_image(f.width_px, f.height_px, det, 0);
    r.open_beam = analysis::open_beam_image(f.width_px, f.height_px, sm.incident_counts, det, 0);
    quantise(r.dark);
    quantise(r.open_beam);
    return r;
}

std::vector<MemberResult> run_members(const Setup& s, const Frames& f, const std::vector<Job>& jobs,
                                      Log* log) {
    std::vector<MemberResult> out(jobs.size());
    std::vector<fs::path> obs_file(jobs.size());
    std::vector<size_t> todo;
    for (size_t i = 0; i < jobs.size(); ++i) {
        Knobs physics = jobs[i].knobs;
        std::string text = s.workflow_text;
        for (const auto& a : run_overrides(s, f, physics, jobs[i].seed))
            text += "\n" + a;
        obs_file[i] = s.cache / ("obs_" + fingerprint(text + "|" +
                                                      observables_key(s, f, jobs[i].knobs,
                                                                      jobs[i].noise_seed)) +
                                 ".json");
        if (fs::exists(obs_file[i])) {
            const nlohmann::json j = read_json_file(obs_file[i]);
            MemberResult& m = out[i];
            m.profiles.labels = j.at("labels").get<std::vector<std::string>>();
            m.profiles.group = j.at("group").get<std::vector<std::string>>();
            m.profiles.coordinate_m = j.at("coordinate_m").get<std::vector<double>>();
            for (const auto& v : j.at("value"))
                m.profiles.value.push_back(v.is_null() ? NAN : v.get<double>());
            for (const auto& v : j.at("delta_relative"))
                m.delta_relative.push_back(v.is_null() ? NAN : v.get<double>());
            m.run_reused = true;
        } else {
            todo.push_back(i);
        }
    }
    if (todo.empty())
        return out;
    fs::create_directories(s.cache);
    std::mutex log_mutex;
    const double t0 = wall_seconds();
    // Distinct coupled runs first (imaging effects share a run), then the imaging of each job.
    std::vector<size_t> distinct;
    {
        std::vector<std::string> seen;
        for (size_t i : todo) {
            std::string key;
            for (const auto& a : run_overrides(s, f, jobs[i].knobs, jobs[i].seed))
                key += a + "\n";
            if (std::find(seen.begin(), seen.end(), key) == seen.end()) {
                seen.push_back(key);
                distinct.push_back(i);
            }
        }
    }
    std::vector<double> run_wall(jobs.size(), 0.0);
    std::vector<char> run_reused(jobs.size(), 1);
    run_pooled(distinct.size(), s.jobs, [&](size_t t) {
        const size_t i = distinct[t];
        const double t1 = wall_seconds();
        bool reused = false;
        coupled_run(s, f, jobs[i].knobs, jobs[i].seed, &reused);
        run_wall[i] = wall_seconds() - t1;
        run_reused[i] = reused;
    });
    run_pooled(todo.size(), s.jobs, [&](size_t t) {
        const size_t i = todo[t];
        MemberResult& m = out[i];
        const fs::path run = coupled_run(s, f, jobs[i].knobs, jobs[i].seed);
        const bool reused = run_reused[i];
        const double t2 = wall_seconds();
        const Rendered r = render_run(s, f, run, jobs[i].knobs, jobs[i].noise_seed);
        const analysis::ExperimentAnalysis a =
            analysis::analyse_experiment(r.raw, r.dark, r.open_beam, f.decl, s.bins);
        m.profiles = a.profiles;
        m.delta_relative = a.delta_last.relative();
        m.run_wall_s = run_wall[i];
        m.imaging_wall_s = wall_seconds() - t2;
        m.run_reused = reused;
        auto nan_null = [](const std::vector<double>& v) {
            nlohmann::json j = nlohmann::json::array();
            for (double x : v)
                j.push_back(std::isfinite(x) ? nlohmann::json(x) : nlohmann::json(nullptr));
            return j;
        };
        write_file_atomic(obs_file[i],
                          nlohmann::json{{"labels", m.profiles.labels},
                                         {"group", m.profiles.group},
                                         {"coordinate_m", m.profiles.coordinate_m},
                                         {"value", nan_null(m.profiles.value)},
                                         {"delta_relative", nan_null(m.delta_relative)},
                                         {"run", run.string()},
                                         {"run_wall_s", m.run_wall_s},
                                         {"imaging_wall_s", m.imaging_wall_s}}
                              .dump());
        if (log) {
            std::lock_guard<std::mutex> g(log_mutex);
            char b[256];
            std::snprintf(b, sizeof b, "member seed %ld: run %.1f s%s, imaging %.1f s (%s)",
                          jobs[i].seed, m.run_wall_s, reused ? " (reused)" : "",
                          m.imaging_wall_s, run.filename().c_str());
            log->line(b);
        }
    });
    if (log)
        log->line("grain_liquid: " + std::to_string(todo.size()) + " member(s) in " +
                  std::to_string(wall_seconds() - t0) + " s");
    return out;
}

} // namespace mush::diagnose::grain_liquid

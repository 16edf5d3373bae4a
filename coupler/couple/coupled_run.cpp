#include "coupled_run.hpp"

#include "common/error.hpp"
#include "common/plot.hpp"
#include "common/progress.hpp"
#include "common/run_directory.hpp"
#include "exchange/channel.hpp"
#include "exchange/endpoint.hpp"
#include "exchange/node_kind.hpp"
#include "message_file.hpp"
#include "process.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <unistd.h>

namespace mush::coupler {

using namespace mush::exchange;

long latest_checkpoint(const std::filesystem::path& run_dir) {
    std::filesystem::path p = run_dir / "checkpoints" / "latest.json";
    if (!std::filesystem::exists(p))
        return -1;
    std::ifstream in(p);
    nlohmann::json j;
    try {
        in >> j;
        return j.at("step").get<long>();
    } catch (const std::exception& e) {
        throw InputError("checkpoint record '" + p.string() + "' is unreadable: " + e.what());
    }
}

namespace {
// The parallel scheme's forces for the step after a checkpoint (computed, not yet applied).
std::string pending_forces_file(long step) {
    return "pending_dem_input_step_" + std::to_string(step) + ".h5";
}

Message pending_forces(const std::filesystem::path& run_dir, long step) {
    const std::filesystem::path rec =
        run_dir / "checkpoints" / ("step_" + std::to_string(step) + ".json");
    nlohmann::json j;
    try {
        std::ifstream in(rec);
        in >> j;
    } catch (const std::exception& e) {
        throw InputError("checkpoint record '" + rec.string() + "' is unreadable: " + e.what());
    }
    if (!j.contains("pending_dem_input"))
        throw InputError("checkpoint record '" + rec.string() + "' was written by the " +
                         j.value("scheme", std::string("serial")) +
                         " scheme and holds no pending forces; resume it with "
                         "coupling.scheme = serial");
    return load_message(j["pending_dem_input"].get<std::string>(), dem_input());
}
} // namespace

CoupledRunTimings run_coupled(const CoupledRunConfig& cfg, RunDirectory& rd, Summary& summary) {
    CoupledRunTimings t;
    double t_start = wall_seconds();
    Channel::remove_stale();
    std::string prefix = "mush." + std::to_string(::getpid());
    Channel c_state = Channel::create(channel_name(prefix, dem_state()), cfg.capacity_bytes);
    Channel c_dem_in = Channel::create(channel_name(prefix, dem_input()), cfg.capacity_bytes);
    Channel c_lbm_in = Channel::create(channel_name(prefix, lbm_input()), cfg.capacity_bytes);
    Channel c_lbm_out = Channel::create(channel_name(prefix, lbm_output()), cfg.capacity_bytes);

    auto launch = [&](const ComponentLaunch& c) {
        std::filesystem::path out = rd.path() / c.role;
        std::filesystem::create_directories(out);
        std::vector<std::string> argv{c.executable};
        argv.insert(argv.end(), c.args.begin(), c.args.end());
        argv.push_back("--couple.prefix=" + prefix);
        // A component may wait on the coupler while the coupler waits on the other component:
        // its patience must outlast the coupler's, so that the coupler names the right culprit.
        argv.push_back("--couple.timeout_s=" + std::to_string(2.0 * cfg.timeout_s + 2.0));
        argv.push_back("--couple.startup_timeout_s=" +
                       std::to_string(2.0 * cfg.startup_timeout_s + 2.0));
        argv.push_back("--out=" + out.string());
        argv.push_back("--couple.checkpoint_dir=" + (out / "checkpoints").string());
        if (cfg.restart_step >= 0)
            argv.push_back("--couple.restart=" +
                           checkpoint_path((out / "checkpoints").string(), cfg.restart_step));
        std::filesystem::create_directories(out / "checkpoints");
        std::string line;
        for (const auto& a : argv)
            line += a + " ";
        rd.log().line("starting " + c.role + ": " + line);
        return ChildProcess(c.role, argv, (out / "console.txt").string());
    };
    if (!cfg.record_dir.empty()) {
        // A record replays on its own: each component's executable and arguments go with it.
        std::filesystem::create_directories(cfg.record_dir);
        for (const ComponentLaunch* c : {&cfg.dem, &cfg.lbm}) {
            std::string text = c->executable + "\n";
            for (const auto& a : c->args)
                text += a + "\n";
            write_file_atomic(cfg.record_dir / (c->role + ".args"), text);
        }
    }
    ChildProcess dem = launch(cfg.dem);
    ChildProcess lbm = launch(cfg.lbm);

    long step = 0;
    auto failure = [&](ChildProcess& who, ChildProcess& other, const std::string& how) {
        other.stop();
        return RuntimeFailure(
            "the " + who.role() + " component (" + who.executable_name() + ", pid " +
            std::to_string(who.pid()) + ") " + how + " at coupling step " + std::to_string(step) +
            "; the other component was stopped. Its last output:\n" + who.console_tail());
    };
    WaitPolicy wait{cfg.timeout_s, [&] {
                        if (!dem.running())
                            throw failure(dem, lbm, dem.describe());
                        if (!lbm.running())
                            throw failure(lbm, dem, lbm.describe());
                    }};
    Channel w_dem = Channel::open(c_dem_in.name(), Role::Writer);
    Channel w_lbm = Channel::open(c_lbm_in.name(), Role::Writer);
    Channel r_state = Channel::open(c_state.name(), Role::Reader);
    Channel r_lbm = Channel::open(c_lbm_out.name(), Role::Reader);

    Mapping mapping(cfg.lattice, cfg.mapping);
    Message state(dem_state()), lbm_in(lbm_input()), lbm_out(lbm_output()), dem_in(dem_input());

    // Exchange calls: the time spent blocked is "waiting" (the solvers' work), the rest is
    // "exchange" (encoding, copying, checking).
    auto timed_receive = [&](Channel& c, Message& m, const char* what, ChildProcess& from,
                             ChildProcess& other) {
        double w0 = c.waited_s(), t0 = wall_seconds();
        try {
            c.receive_into(m, wait);
        } catch (const ChannelError& e) {
            if (!from.running())
                throw failure(from, other, from.describe());
            if (std::string(e.what()).find("hung") != std::string::npos)
                throw failure(from, other, std::string("stopped answering (") + what + ")");
            throw failure(from, other, std::string("sent a bad message: ") + e.what());
        }
        double dt = wall_seconds() - t0, dw = c.waited_s() - w0;
        t.waiting_s += dw;
        t.exchange_s += dt - dw;
        (&from == &dem ? t.dem_s : t.lbm_s) += dw;
    };
    auto timed_publish = [&](Channel& c, const Message& m, ChildProcess& to, ChildProcess& other) {
        double w0 = c.waited_s(), t0 = wall_seconds();
        try {
            c.publish(m, wait);
        } catch (const ChannelError& e) {
            throw failure(to, other, std::string("stopped reading: ") + e.what());
        }
        double dt = wall_seconds() - t0, dw = c.waited_s() - w0;
        t.waiting_s += dw;
        t.exchange_s += dt - dw;
    };
    if (!cfg.record_dir.empty())
        std::filesystem::create_directories(cfg.record_dir);
    if (!cfg.dump_dir.empty())
        std::filesystem::create_directories(cfg.dump_dir);
    auto keep = [&](const Message& m) {
        char name[64];
        if (!cfg.record_dir.empty()) {
            std::snprintf(name, sizeof name, "%06ld_%s.h5", step, m.spec().name.c_str());
            save_message(cfg.record_dir, name, m);
        }
        if (!cfg.dump_dir.empty())
            save_message(cfg.dump_dir, m.spec().name + ".h5", m);
    };

    // The per-step tables are streams, like the log: appended and flushed row by row, so that
    // memory stays flat however long the run (a resumed run first cuts them back to its
    // checkpoint, atomically).
    long first = 1;
    auto open_table = [&](const std::string& name, const std::string& header, size_t columns) {
        std::filesystem::path p = rd.path() / name;
        std::string kept = header;
        if (cfg.restart_step >= 0) {
            // Whole rows of consecutive steps up to the checkpoint; a row cut short by the
            // crash, or anything after the checkpoint, is dropped.
            std::ifstream old(p);
            std::string line;
            long expect = 1;
            while (std::getline(old, line)) {
                if (line.empty() || line[0] == '#')
                    continue;
                std::istringstream fields(line);
                long row_step = 0;
                size_t count = 0;
                std::string f;
                if (!(fields >> row_step))
                    break;
                for (count = 1; fields >> f; ++count) {
                }
                if (row_step != expect || row_step > cfg.restart_step || count != columns)
                    break;
                kept += line + "\n";
                ++expect;
            }
        }
        write_file_atomic(p, kept);
        std::ofstream out(p, std::ios::app);
        if (!out)
            throw RuntimeFailure("cannot append to '" + p.string() + "'");
        out.precision(17);
        return out;
    };
    std::ofstream series =
        open_table("coupling.dat",
                   "# step time_s mean_solid_fraction liquid_force_on_grains_x_N "
                   "liquid_force_on_grains_y_N mean_pressure_change_Pa (the means over the nodes "
                   "that carry liquid)\n",
                   6);
    std::ofstream timings =
        open_table("timings.dat", "# per coupling step, s: step mapping exchange lbm dem\n", 5);
    if (cfg.restart_step >= 0) {
        first = cfg.restart_step + 1;
        rd.log().line("resuming from the checkpoint set of coupling step " +
                      std::to_string(cfg.restart_step));
    }
    step = first - 1;
    {
        // The DEM may generate its sample first: wait long, but watch both children meanwhile.
        WaitPolicy patient = wait;
        patient.timeout_s = std::max(cfg.timeout_s, cfg.startup_timeout_s);
        std::swap(wait, patient);
        timed_receive(r_state, state, "the initial grain state", dem, lbm);
        std::swap(wait, patient);
    }
    keep(state);
    // Parallel scheme: dem_in holds the forces the DEM takes next, those of the previous liquid
    // step: none before the first, and on a resumed run the ones its checkpoint kept.
    if (cfg.parallel) {
        const size_t nb = state.dim("n_bodies");
        dem_in.put("body_force", std::vector<double>(2 * nb, 0.0), {nb, 2});
        dem_in.put("body_torque", std::vector<double>(nb, 0.0), {nb});
        if (cfg.restart_step >= 0)
            dem_in = pending_forces(rd.path(), cfg.restart_step);
    }
    // Start-up (sample generation, first exchange) is reported apart from the coupled loop.
    const double startup_s = wall_seconds() - t_start;
    const double t_loop = wall_seconds();
    t.waiting_s = t.exchange_s = t.mapping_s = 0;
    Progress progress("coupled", static_cast<double>(cfg.steps - first + 1), "steps", &rd.log());
    for (step = first; step <= cfg.steps; ++step) {
        const CoupledRunTimings before = t;
        // A checkpoint of the state after step k is asked for with the messages of step k + 1
        // and is consistent once both components have answered them.
        long prev = step - 1;
        bool checkpoint = cfg.checkpoint_every > 0 && prev > 0 &&
                          prev % cfg.checkpoint_every == 0 && prev != cfg.restart_step;
        const auto send_dem = [&] {
            dem_in.step = step;
            dem_in.command = checkpoint ? "checkpoint" : "advance";
            keep(dem_in);
            timed_publish(w_dem, dem_in, dem, lbm);
        };
        // Parallel: the DEM starts on the previous step's forces before the liquid's step; the
        // forces it will take next are part of the checkpoint of the state after `prev`.
        if (cfg.parallel) {
            if (checkpoint)
                save_message(rd.path() / "checkpoints", pending_forces_file(prev), dem_in);
            send_dem();
        }
        double m0 = wall_seconds();
        mapping.to_lattice(state, lbm_in);
        lbm_in.step = step;
        lbm_in.command = checkpoint ? "checkpoint" : "advance";
        t.mapping_s += wall_seconds() - m0;
        keep(lbm_in);
        timed_publish(w_lbm, lbm_in, lbm, dem);
        timed_receive(r_lbm, lbm_out, "hydrodynamic forces", lbm, dem);
        keep(lbm_out);
        m0 = wall_seconds();
        mapping.to_bodies(lbm_out, dem_in);
        t.mapping_s += wall_seconds() - m0;
        if (!cfg.parallel)
            send_dem();
        timed_receive(r_state, state, "the grain state", dem, lbm);
        keep(state);
        if (checkpoint) {
            nlohmann::json rec{
                {"step", prev},
                {"scheme", cfg.parallel ? "parallel" : "serial"},
                {"dem", checkpoint_path((rd.path() / "dem" / "checkpoints").string(), prev)},
                {"lbm", checkpoint_path((rd.path() / "lbm" / "checkpoints").string(), prev)}};
            if (cfg.parallel)
                rec["pending_dem_input"] =
                    (rd.path() / "checkpoints" / pending_forces_file(prev)).string();
            std::filesystem::create_directories(rd.path() / "checkpoints");
            rd.write_json("checkpoints/step_" + std::to_string(prev) + ".json", rec);
            rd.write_json("checkpoints/latest.json", rec);
            series.flush();
            timings.flush();
        }

        const auto& frac = lbm_in.f64("solid_fraction");
        const auto& kinds = lbm_in.u8("node_kind");
        const auto& f = dem_in.f64("body_force");
        const auto& p = lbm_out.f64("pressure");
        // Over the nodes that carry liquid: walls and the solid zone have no pressure (the LBM
        // reports 0 there, which diluted the mean by their share) and keep a stale fraction.
        double fs = 0, fx = 0, fy = 0, ps = 0;
        size_t liquid = 0;
        for (size_t n = 0; n < frac.size(); ++n) {
            if (!exchange::carries_liquid(kinds[n]))
                continue;
            fs += frac[n];
            ps += p[n];
            ++liquid;
        }
        const double per = liquid ? 1.0 / double(liquid) : std::nan("");
        for (size_t b = 0; b < f.size() / 2; ++b) {
            fx += f[2 * b];
            fy += f[2 * b + 1];
        }
        series << step << " " << state.time_s << " " << fs * per << " " << fx << " " << fy << " "
               << ps * per << "\n";
        timings << step << " " << t.mapping_s - before.mapping_s << " "
                << t.exchange_s - before.exchange_s << " " << t.lbm_s - before.lbm_s << " "
                << t.dem_s - before.dem_s << "\n";
        progress.update(static_cast<double>(step - first + 1));
    }
    progress.finish();
    // Stop both: each gets its last message with command "stop" and must exit 0.
    step = cfg.steps;
    lbm_in.command = "stop";
    dem_in.command = "stop";
    timed_publish(w_lbm, lbm_in, lbm, dem);
    timed_publish(w_dem, dem_in, dem, lbm);
    bool dem_ok = dem.wait_exit(cfg.timeout_s), lbm_ok = lbm.wait_exit(cfg.timeout_s);
    if (!dem_ok)
        throw failure(dem, lbm, "did not finish cleanly (" + dem.describe() + ")");
    if (!lbm_ok)
        throw failure(lbm, dem, "did not finish cleanly (" + lbm.describe() + ")");

    t.total_s = wall_seconds() - t_loop;
    series.close();
    timings.close();
    if (!series || !timings)
        throw RuntimeFailure("cannot write coupling.dat / timings.dat in '" + rd.path().string() +
                             "' (disk full?)");
    std::string why;
    if (!draw_plot(rd.path(), "coupling",
                   gnuplot_preamble("coupling") +
                       "set multiplot layout 2,1\nset xlabel 'coupling step'\n"
                       "set ylabel 'liquid force on all grains (N)'\n"
                       "plot 'coupling.dat' u 1:4 w l t 'F_x', '' u 1:5 w l t 'F_y'\n"
                       "set ylabel 'mean liquid pressure change (Pa)'\n"
                       "plot 'coupling.dat' u 1:6 w l t 'dp'\nunset multiplot",
                   &why))
        rd.log().line("plot skipped: " + why);
    summary.set("coupling_steps", cfg.steps);
    summary.set("resumed_from_step", cfg.restart_step);
    summary.set("bodies", state.dim("n_bodies"));
    summary.set("circles", state.dim("n_circles"));
    summary.set("lattice_nodes", cfg.lattice.nodes());
    summary.set("final_time_s", state.time_s);
    summary.set("dem_exit", dem.describe());
    summary.set("lbm_exit", lbm.describe());
    summary.wall_time("startup", startup_s);
    summary.wall_time("total", t.total_s);
    summary.wall_time("mapping", t.mapping_s);
    summary.wall_time("exchange", t.exchange_s);
    summary.wall_time("waiting_for_solvers", t.waiting_s);
    summary.wall_time("dem", t.dem_s);
    summary.wall_time("lbm", t.lbm_s);
    summary.set("coupling_overhead_fraction", (t.mapping_s + t.exchange_s) / t.total_s);
    return t;
}

} // namespace mush::coupler

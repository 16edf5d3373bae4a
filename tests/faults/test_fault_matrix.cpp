// The fault matrix: SIGKILL, SIGSTOP and abort() injected into each of the three processes of a
// small coupled run (the DEM peer, the LBM peer, the coupler) at random coupling steps, 20 trials
// each. Every trial must end within the configured timeout with a message naming the failed
// process and its last step, leave no process running, leave no shared-memory segment that the
// next run does not clean up, keep the last checkpoint intact, and `--restart` from it must end
// bitwise equal to an uninterrupted run.
//
// The peers (tests/coupler/peer_*.cpp) stand in for mush-dem and mush-lbm to keep 180 trials
// within a minute: the coupler, the channels, the Endpoint and the checkpoint/restart protocol
// are the ones every component uses. tests/faults/test_faults_real_components.cpp repeats the
// coupler faults with the real components.
#include "common/h5io.hpp"
#include "exchange/channel.hpp"
#include "exchange/endpoint.hpp"
#include "fault_trials.hpp"

#include <catch2/catch.hpp>
#include <map>
#include <nlohmann/json.hpp>
#include <random>
#include <sys/wait.h>
#include <unistd.h>

using namespace mush::faults;

namespace {

constexpr double timeout_s = 0.5; // coupling.timeout_s of the trials
constexpr int trials_per_fault = 20;
constexpr int restarts_per_fault = 5; // a sample: restarts are checked on the first 5 of 20

struct Reference {
    std::string dem_summary, coupling;
};

const Reference& reference() {
    static Reference r = [] {
        fs::path dir = fs::temp_directory_path() / ("mush-faults-ref-" + std::to_string(getpid()));
        fs::remove_all(dir);
        fs::create_directories(dir);
        write_case(dir / "case.ini", timeout_s);
        auto rc =
            run_to_end({{dir, {(dir / "case.ini").string(), "--out=" + (dir / "run").string()}}});
        REQUIRE(rc[0] == 0);
        return Reference{mush::test::slurp(dir / "run" / "dem" / "summary.json"),
                         mush::test::slurp(dir / "run" / "coupling.dat")};
    }();
    return r;
}

// The last consistent checkpoint after a fault at step n: the checkpoint of step k is asked for
// with the messages of step k + 1 and recorded once step k + 1 is complete, so k <= n - 2.
long expected_checkpoint(long n) {
    return (n - 2) / case_checkpoint_every * case_checkpoint_every;
}

std::string role_of(const std::string& victim) {
    return victim == "peer-dem" ? "dem" : "lbm";
}

struct Tally {
    int trials = 0, restarted = 0;
    double slowest_notice_s = 0;
};

void check_trial(const Trial& t, Tally& tally) {
    INFO("trial: " << t.fault << " of " << t.victim << " at coupling step " << t.step << " in "
                   << t.dir.string() << "\ncoupler output:\n"
                   << t.output << "\ndem console:\n"
                   << t.dem_console << "\nlbm console:\n"
                   << t.lbm_console);
    ++tally.trials;
    REQUIRE_FALSE(t.timed_out);
    REQUIRE(t.fault_time > 0); // the victim reached the step and failed there
    const std::string step = std::to_string(t.step);
    // How long the others took to notice and end, from the victim's own time stamp.
    const double notice_s = t.all_gone_time - t.fault_time;
    tally.slowest_notice_s = std::max(tally.slowest_notice_s, notice_s);
    if (t.victim != "mush-couple") {
        // The coupler names the component, how it failed and the step, and exits 1.
        CHECK(WIFEXITED(t.coupler_status));
        CHECK(WEXITSTATUS(t.coupler_status) == 1);
        CHECK(t.output.find("the " + role_of(t.victim) + " component (") != std::string::npos);
        CHECK(t.output.find("at coupling step " + step + ";") != std::string::npos);
        if (t.fault == "kill")
            CHECK(t.output.find("killed by signal 9") != std::string::npos);
        if (t.fault == "abort")
            CHECK(t.output.find("killed by signal 6") != std::string::npos);
        if (t.fault == "stop") {
            CHECK(t.output.find("stopped answering") != std::string::npos);
            CHECK(notice_s > timeout_s - 0.05);
            CHECK(notice_s < timeout_s + 2.0);
        } else {
            CHECK(notice_s < 2.0);
        }
        // The coupler ended normally: it removed its segments.
        CHECK(segments_of(t.coupler) == 0);
    } else {
        // Both components name the coupler and the last step they received, and exit.
        const std::string last = t.step == 1
                                     ? "no coupling step received yet"
                                     : "last coupling step received: " + std::to_string(t.step - 1);
        bool late_start = false;
        for (const std::string* console : {&t.dem_console, &t.lbm_console}) {
            CHECK(console->find("failed: channel") != std::string::npos);
            if (console->find("did not appear within") != std::string::npos) {
                // Killed at step 1 before this component opened its channels, and another
                // trial's coupler start removed the dead coupler's segments meanwhile: the
                // component gives up after its open timeout, saying so: which coupler it
                // waited for, for how long, and that the coupler is gone.
                CHECK(console->find("the coupler (pid " + std::to_string(t.coupler) + ")") !=
                      std::string::npos);
                CHECK(console->find("it is no longer running") != std::string::npos);
                CHECK(console->find("(couple.timeout_s)") != std::string::npos);
                late_start = true;
                continue;
            }
            CHECK(console->find("the coupler (the ") != std::string::npos);
            CHECK(console->find("pid " + std::to_string(t.coupler) + ")") != std::string::npos);
            CHECK(console->find(last) != std::string::npos);
            if (t.fault == "stop")
                CHECK(console->find("it is hung") != std::string::npos);
            else
                CHECK(console->find(") died while this process waited") != std::string::npos);
        }
        if (t.fault == "stop") {
            // Components wait 2 timeout + 2 s on the coupler (so the coupler names a culprit).
            // Its silence starts at its last heartbeat (stamped while it waits on a channel),
            // which precedes the fault's time stamp by the step's work: 0.11 s once in a
            // fresh-clone CI run (2.92 s noticed, the components saying 3.03 s of silence).
            CHECK(notice_s > 2 * timeout_s + 2 - 0.25);
            CHECK(notice_s < 2 * timeout_s + 2 + 2.0);
        } else {
            CHECK(notice_s < (late_start ? 2 * timeout_s + 2 + 1.0 : 2.0));
            CHECK(WIFSIGNALED(t.coupler_status));
            CHECK(WTERMSIG(t.coupler_status) == (t.fault == "kill" ? SIGKILL : SIGABRT));
        }
    }
    // The last consistent checkpoint names two intact component files.
    const fs::path run = t.dir / "run";
    const long k = expected_checkpoint(t.step);
    if (k <= 0) {
        CHECK_FALSE(fs::exists(run / "checkpoints" / "latest.json"));
        return;
    }
    nlohmann::json latest =
        nlohmann::json::parse(std::ifstream(run / "checkpoints" / "latest.json"));
    CHECK(latest["step"].get<long>() == k);
    {
        auto f = mush::h5::open_file(latest["dem"].get<std::string>());
        std::vector<hsize_t> shape;
        auto pos = mush::h5::read<double>(f, "position", &shape, 2);
        CHECK(pos.size() == 8);
        auto g = mush::h5::open_file(latest["lbm"].get<std::string>());
        CHECK(mush::h5::read_attr_int(g, "step") == k);
    }
}

// Resumes a sample of the trials from their last checkpoint (a few at a time) and compares each
// with the uninterrupted run, byte for byte.
void restart_and_compare(const std::vector<Trial>& trials, Tally& tally) {
    std::vector<const Trial*> chosen;
    std::map<std::string, int> per_fault;
    for (const auto& t : trials)
        if (expected_checkpoint(t.step) > 0 && per_fault[t.fault]++ < restarts_per_fault)
            chosen.push_back(&t);
    std::vector<std::pair<fs::path, std::vector<std::string>>> runs;
    for (const Trial* t : chosen)
        runs.push_back({t->dir / "restart", {"--restart", (t->dir / "run").string()}});
    auto codes = run_to_end(runs, 6);
    for (size_t i = 0; i < chosen.size(); ++i) {
        const Trial& t = *chosen[i];
        const fs::path run = t.dir / "run";
        INFO("restart of trial: " << t.fault << " of " << t.victim << " at step " << t.step
                                  << " in " << t.dir.string() << "\n"
                                  << mush::test::slurp(t.dir / "restart" / "out.txt"));
        CHECK(codes[i] == 0);
        ++tally.restarted;
        CHECK(mush::test::slurp(run / "dem" / "summary.json") == reference().dem_summary);
        CHECK(mush::test::slurp(run / "coupling.dat") == reference().coupling);
        // The coupler that resumed removed the segments a dead coupler had left.
        CHECK(segments_of(t.coupler) == 0);
    }
}

void matrix_for(const std::string& victim, unsigned seed, size_t parallel) {
    reference();
    std::mt19937 rng(seed);
    std::uniform_int_distribution<long> pick(1, case_steps);
    std::vector<Trial> trials;
    const fs::path base =
        fs::temp_directory_path() / ("mush-faults-" + victim + "-" + std::to_string(getpid()));
    for (std::string fault : {"kill", "stop", "abort"})
        for (int i = 0; i < trials_per_fault; ++i) {
            Trial t;
            t.victim = victim;
            t.fault = fault;
            // The edges always, the rest at random: the first step (before any checkpoint;
            // the components still on their first-message patience) and the last.
            t.step = i == 0 ? 1 : i == 1 ? case_steps : pick(rng);
            t.dir = base / (fault + "-" + std::to_string(i));
            trials.push_back(t);
        }
    double t0 = realtime();
    run_trials(trials, timeout_s, parallel);
    double t_trials = realtime() - t0;
    Tally tally;
    for (const auto& t : trials)
        check_trial(t, tally);
    restart_and_compare(trials, tally);
    // Segments of couplers that died and whose run was not resumed: the next coupler start (or
    // `mush exchange clean`) removes them since their creator is gone.
    mush::exchange::Channel::remove_stale();
    for (const auto& t : trials)
        CHECK(segments_of(t.coupler) == 0);
    WARN(victim << ": " << tally.trials << " trials in " << t_trials << " s, " << tally.restarted
                << " restarted bitwise equal; slowest notice " << tally.slowest_notice_s << " s");
    fs::remove_all(base);
}

} // namespace

TEST_CASE("faults in the DEM: kill, stop, abort at random coupling steps, 20 trials each",
          "[dem]") {
    matrix_for("peer-dem", 101, 6);
}

TEST_CASE("faults in the LBM: kill, stop, abort at random coupling steps, 20 trials each",
          "[lbm]") {
    matrix_for("peer-lbm", 202, 6);
}

TEST_CASE("faults in the coupler: kill, stop, abort at random coupling steps, 20 trials each",
          "[coupler]") {
    matrix_for("mush-couple", 303, 10);
}

// The rare trial above where a component never saw its channels (the coupler killed before it
// created them, or its segments removed meanwhile): the component's message names the coupler it
// waited for, its pid, whether it is alive, the channel and the timeout.
TEST_CASE("a component whose channels never appear names the coupler it waited for", "[coupler]") {
    pid_t gone = fork();
    if (gone == 0)
        _exit(0);
    REQUIRE(gone > 0);
    waitpid(gone, nullptr, 0); // a coupler pid that no longer runs
    const std::string dead_prefix = "mush." + std::to_string(gone);
    try {
        mush::exchange::Endpoint e(dead_prefix, mush::exchange::ComponentRole::Lbm, 0.2, 1.0);
        FAIL("opened channels nobody created");
    } catch (const mush::exchange::ChannelError& e) {
        const std::string what = e.what();
        INFO(what);
        CHECK(what.find("channel '" + dead_prefix +
                        ".lbm_input' did not appear within 0.2 s "
                        "(couple.timeout_s)") != std::string::npos);
        CHECK(what.find("lbm component waited for the coupler (pid " + std::to_string(gone) +
                        ")") != std::string::npos);
        CHECK(what.find("it is no longer running") != std::string::npos);
    }
    // A coupler that is alive (this process) but never creates them.
    const std::string live_prefix = "mush.nochannels." + std::to_string(getpid());
    try {
        mush::exchange::Endpoint e(live_prefix, mush::exchange::ComponentRole::Dem, 0.2, 1.0);
        FAIL("opened channels nobody created");
    } catch (const mush::exchange::ChannelError& e) {
        const std::string what = e.what();
        INFO(what);
        CHECK(what.find("dem component waited for the coupler (pid " + std::to_string(getpid()) +
                        ")") != std::string::npos);
        CHECK(what.find("it is running but has not created it") != std::string::npos);
    }
}

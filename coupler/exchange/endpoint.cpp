#include "endpoint.hpp"

#include "common/options.hpp"

#include <algorithm>
#include <cerrno>
#include <csignal>
#include <cstdio>

namespace mush::exchange {

std::string checkpoint_path(const std::string& dir, long step) {
    char name[32];
    std::snprintf(name, sizeof name, "step_%08ld.h5", step);
    return dir + "/" + name;
}

std::string channel_name(const std::string& prefix, const MessageSpec& m) {
    return prefix + "." + m.name;
}

void declare_coupling_options(Options& o) {
    o.text("couple.prefix", "",
           "shared-memory channel prefix given by mush-couple; empty for a standalone run");
    o.real("couple.timeout_s", 10.0, "s", "a coupling peer silent this long is reported as hung",
           0.1, 86400.0);
    o.real("couple.startup_timeout_s", 3600.0, "s",
           "patience for the first message (the DEM may generate its sample first)", 0.1, 1e7);
    o.text("couple.restart", "",
           "checkpoint file this component resumes from (set by mush-couple --restart)");
    o.text("couple.checkpoint_dir", "",
           "where this component writes checkpoints when the coupler asks (step_<k>.h5)");
    o.integer("couple.substeps", 1, "1",
              "DEM steps per coupling step (set by mush-couple from coupling.n_sub)", 1, 100000000);
}

namespace {
// The coupler's pid from the prefix it hands its components ("mush.<pid>"); 0 if not of that form.
pid_t coupler_pid_of(const std::string& prefix) {
    const auto dot = prefix.rfind('.');
    if (dot == std::string::npos || dot + 1 >= prefix.size() ||
        prefix.find_first_not_of("0123456789", dot + 1) != std::string::npos)
        return 0;
    return static_cast<pid_t>(std::stol(prefix.substr(dot + 1)));
}

// Opens a channel the coupler creates. If it never appears, says which process was waited
// for (the coupler, its pid, whether it is still alive), for how long, and which component.
Channel open_from_coupler(const std::string& prefix, const MessageSpec& m, Role role,
                          double timeout_s, ComponentRole component) {
    const std::string name = channel_name(prefix, m);
    try {
        return Channel::open(name, role, timeout_s);
    } catch (const ChannelError& e) {
        if (std::string(e.what()).find("did not appear") == std::string::npos)
            throw;
        const pid_t coupler = coupler_pid_of(prefix);
        const bool alive = coupler > 0 && (::kill(coupler, 0) == 0 || errno == EPERM);
        char waited[32];
        std::snprintf(waited, sizeof waited, "%.3g s", timeout_s);
        std::string who = coupler > 0 ? "the coupler (pid " + std::to_string(coupler) + ")"
                                      : std::string("the coupler (prefix '" + prefix + "')");
        std::string state = coupler <= 0 ? "is it running?"
                            : alive      ? "it is running but has not created it"
                                         : "it is no longer running (it died or was killed "
                                           "before this component started waiting)";
        throw ChannelError("channel '" + name + "' did not appear within " + waited +
                           " (couple.timeout_s): this " +
                           (component == ComponentRole::Dem ? "dem" : "lbm") +
                           " component waited for " + who + ", which creates it; " + state +
                           " [no coupling step received yet]");
    }
}
} // namespace

Endpoint::Endpoint(const std::string& prefix, ComponentRole role, double timeout_s,
                   double startup_timeout_s)
    : role_(role), wait_{timeout_s, {}, timeout_s}, startup_timeout_s_(startup_timeout_s),
      in_(open_from_coupler(prefix, role == ComponentRole::Dem ? dem_input() : lbm_input(),
                            Role::Reader, timeout_s, role)),
      out_(open_from_coupler(prefix, role == ComponentRole::Dem ? dem_state() : lbm_output(),
                             Role::Writer, timeout_s, role)) {}

namespace {
// A channel error seen by a component, with what the channel cannot know: which component and
// the last coupling step it received (the coupler's own message names the step from its side).
[[noreturn]] void rethrow_with_step(const ChannelError& e, ComponentRole role, long step) {
    throw ChannelError(std::string(e.what()) + " [" + (role == ComponentRole::Dem ? "dem" : "lbm") +
                       " component, " +
                       (step < 0 ? std::string("no coupling step received yet")
                                 : "last coupling step received: " + std::to_string(step)) +
                       "]");
}
} // namespace

void Endpoint::publish(const Message& m) {
    try {
        out_.publish(m, wait_);
    } catch (const ChannelError& e) {
        rethrow_with_step(e, role_, last_step_);
    }
}

void Endpoint::receive(Message& m) {
    // The first message may be long in coming (the other component starts up); the peers'
    // liveness is checked all the while, so only a hang waits this long.
    WaitPolicy w = wait_;
    if (first_)
        w.timeout_s = std::max(w.timeout_s, startup_timeout_s_);
    try {
        in_.receive_into(m, w);
    } catch (const ChannelError& e) {
        rethrow_with_step(e, role_, last_step_);
    }
    first_ = false;
    last_step_ = m.step;
}

} // namespace mush::exchange

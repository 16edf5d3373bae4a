#include "replay.hpp"

#include "common/error.hpp"
#include "exchange/channel.hpp"
#include "exchange/endpoint.hpp"
#include "message_file.hpp"
#include "process.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <unistd.h>

namespace mush::coupler {

using namespace mush::exchange;

double ReplayReport::max_relative() const {
    double r = 0;
    for (const auto& d : differences)
        r = std::max(r, d.max_recorded > 0 ? d.max_abs / d.max_recorded : d.max_abs);
    return r;
}

ReplayReport replay(const std::filesystem::path& dir, const std::string& role,
                    const std::string& executable, const std::vector<std::string>& args,
                    const std::filesystem::path& out_dir, double timeout_s) {
    if (role != "dem" && role != "lbm")
        throw InputError("--role must be dem or lbm, not '" + role + "'");
    const MessageSpec& in_spec = role == "dem" ? dem_input() : lbm_input();
    const MessageSpec& out_spec = role == "dem" ? dem_state() : lbm_output();
    auto file = [&](long step, const MessageSpec& m) {
        char name[64];
        std::snprintf(name, sizeof name, "%06ld_%s.h5", step, m.name.c_str());
        return dir / name;
    };
    long first = role == "dem" ? 1 : 1, last = 0;
    while (std::filesystem::exists(file(last + 1, in_spec)))
        ++last;
    if (last < 1)
        throw InputError("'" + dir.string() + "' holds no recorded " + in_spec.name +
                         " messages (was the run made with --record?)");

    Channel::remove_stale();
    std::string prefix = "mush." + std::to_string(::getpid());
    Channel c_in = Channel::create(channel_name(prefix, in_spec), 64u << 20);
    Channel c_out = Channel::create(channel_name(prefix, out_spec), 64u << 20);
    std::filesystem::create_directories(out_dir);
    std::vector<std::string> argv{executable};
    argv.insert(argv.end(), args.begin(), args.end());
    argv.push_back("--couple.prefix=" + prefix);
    argv.push_back("--couple.timeout_s=" + std::to_string(2 * timeout_s + 2));
    argv.push_back("--out=" + out_dir.string());
    ChildProcess child(role, argv, (out_dir / "console.txt").string());
    WaitPolicy wait{timeout_s, [&] {
                        if (!child.running())
                            throw RuntimeFailure("the replayed " + role + " component " +
                                                 child.describe() + ":\n" + child.console_tail());
                    }};
    Channel w = Channel::open(c_in.name(), Role::Writer);
    Channel r = Channel::open(c_out.name(), Role::Reader);

    std::map<std::string, ReplayDifference> diff;
    auto compare = [&](const Message& got, const Message& want) {
        for (const auto& d : out_spec.datasets) {
            if (d.dtype != DType::F64)
                continue;
            const auto& a = got.f64(d.name);
            const auto& b = want.f64(d.name);
            auto& e = diff[d.name];
            e.dataset = d.name;
            if (a.size() != b.size())
                throw RuntimeFailure("replay: " + d.name + " has " + std::to_string(a.size()) +
                                     " values, the record " + std::to_string(b.size()));
            for (size_t i = 0; i < a.size(); ++i) {
                e.max_abs = std::max(e.max_abs, std::fabs(a[i] - b[i]));
                e.max_recorded = std::max(e.max_recorded, std::fabs(b[i]));
            }
        }
    };
    Message got(out_spec);
    if (role == "dem") { // the DEM speaks first: its initial state
        r.receive_into(got, wait);
        compare(got, load_message(file(0, out_spec), out_spec));
    }
    for (long step = first; step <= last; ++step) {
        Message in = load_message(file(step, in_spec), in_spec);
        in.command = "advance";
        w.publish(in, wait);
        r.receive_into(got, wait);
        compare(got, load_message(file(step, out_spec), out_spec));
    }
    Message stop = load_message(file(last, in_spec), in_spec);
    stop.command = "stop";
    w.publish(stop, wait);
    child.wait_exit(timeout_s);
    ReplayReport rep;
    rep.steps = last;
    for (auto& [k, v] : diff)
        rep.differences.push_back(v);
    return rep;
}

} // namespace mush::coupler

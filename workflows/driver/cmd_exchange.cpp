#include "commands.hpp"
#include "common/error.hpp"
#include "common/run_directory.hpp"
#include "exchange/channel.hpp"
#include "exchange/schema.hpp"

#include <cstdio>

namespace mush::driver {

int cmd_exchange(const std::vector<std::string>& args) {
    if (args.empty())
        throw InputError("usage: mush exchange dump SEGMENT FILE | schema | clean");
    if (args[0] == "dump") {
        if (args.size() != 3)
            throw InputError("usage: mush exchange dump SEGMENT FILE");
        auto ch = exchange::Channel::open(args[1], exchange::Role::Observer, 2.0);
        auto image = ch.snapshot_image();
        write_file_atomic(
            args[2], std::string_view(reinterpret_cast<const char*>(image.data()), image.size()));
        std::printf("wrote message %lu of channel '%s' (%zu bytes) to %s (open it with h5dump)\n",
                    static_cast<unsigned long>(ch.sequence()), args[1].c_str(), image.size(),
                    args[2].c_str());
        return 0;
    }
    if (args[0] == "schema") {
        std::fputs(exchange::schema_markdown().c_str(), stdout);
        return 0;
    }
    if (args[0] == "clean") {
        int n = exchange::Channel::remove_stale();
        std::printf("removed %d stale segment(s)\n", n);
        return 0;
    }
    throw InputError("mush exchange: unknown subcommand '" + args[0] + "' (dump, schema, clean)");
}

} // namespace mush::driver

// mush-dem: standalone runs of the grain model. Thin: each sub-command lives in app/.
//   mush-dem validate [case...]        run validation cases
//   mush-dem run config.ini [--k=v]    generate or shear (see --help)
#include "app/validate_command.hpp"
#include "common/error.hpp"

#include <cstring>

namespace {
int body(int argc, char** argv) {
    if (argc >= 2 && std::strcmp(argv[1], "validate") == 0)
        return mush::dem::app::validate_command(argc - 2, argv + 2);
    throw mush::InputError("usage: mush-dem validate [case...] | mush-dem run config.ini");
}
} // namespace

int main(int argc, char** argv) { return mush::run_main("mush-dem", body, argc, argv); }

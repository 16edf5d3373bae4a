// mush-dem: standalone runs of the grain model. Thin: each sub-command lives in app/; a coupled
// mode (`--couple`) goes beside them.
//   mush-dem validate [case...] [--exact]   run validation cases
//   mush-dem [config.ini...] [--key=value]  generate or shear (see --help)
#include "app/run_command.hpp"
#include "app/validate_command.hpp"
#include "common/error.hpp"

#include <cstring>

namespace {
int body(int argc, char** argv) {
    if (argc >= 2 && std::strcmp(argv[1], "validate") == 0)
        return mush::dem::app::validate_command(argc - 2, argv + 2);
    return mush::dem::app::run_command(argc, argv);
}
} // namespace

int main(int argc, char** argv) { return mush::run_main("mush-dem", body, argc, argv); }

// mush-lbm: standalone liquid runs. Thin: the run lives in app/standalone.cpp; a coupled mode
// (`--couple`) goes beside it.
//   mush-lbm validate [case...] [--exact]   run the LBM validation cases
//   mush-lbm [config.ini...] [--key=value] --out=DIR   a standalone run (see --help)
#include "app/standalone.hpp"
#include "common/error.hpp"

#include <cstring>

namespace {
int body(int argc, char** argv) {
    if (argc >= 2 && std::strcmp(argv[1], "validate") == 0)
        return mush::lbm::app::validate_command(argc - 2, argv + 2);
    return mush::lbm::app::standalone_command(argc, argv);
}
} // namespace

int main(int argc, char** argv) { return mush::run_main("mush-lbm", body, argc, argv); }

// mush: the driver. `mush run FILE.ini`, `mush validate`, `mush list`, `mush exchange ...`.
#include "commands.hpp"
#include "common/error.hpp"
#include "mush/version.hpp"

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <unistd.h>

namespace mush::driver {

std::string workflows_dir() {
    if (const char* env = std::getenv("MUSH_WORKFLOWS_DIR"))
        return env;
    return MUSH_WORKFLOWS_DIR;
}

std::string bin_dir() {
    // Prefer the folder this executable lives in, so a moved build still finds its siblings.
    char buf[4096];
    ssize_t n = ::readlink("/proc/self/exe", buf, sizeof buf - 1);
    if (n > 0) {
        buf[n] = '\0';
        return std::filesystem::path(buf).parent_path().string();
    }
    return MUSH_BIN_DIR;
}

namespace {
const char* usage =
    "Usage: mush COMMAND ...\n"
    "  mush run FILE.ini [--section.key=value ...] [--out DIR] [--force]\n"
    "                                 run a workflow (see `mush list`)\n"
    "  mush validate [NAME|PREFIX ...] [--json FILE] [--exact] [--list]\n"
    "                                 run the physics validation cases\n"
    "  mush list                      the workflows shipped, one line each\n"
    "  mush diagnose --experiment DIR [--model FILE.ini] --out DIR\n"
    "                                 measured-data loop: residual, missing effect, report\n"
    "  mush synth-experiment --truth FILE.ini --out DIR\n"
    "                                 synthetic grain-liquid experiment (radiographs)\n"
    "  mush exchange dump SEGMENT FILE  write the message in a shared-memory channel as .h5\n"
    "  mush exchange schema           print the exchange schema (markdown)\n"
    "  mush exchange clean            remove stale mush segments of dead processes\n"
    "  mush --version | --help\n";

int body(int argc, char** argv) {
    if (argc < 2) {
        std::fputs(usage, stderr);
        return 2;
    }
    std::string cmd = argv[1];
    std::vector<std::string> args(argv + 2, argv + argc);
    if (cmd == "--help" || cmd == "-h" || cmd == "help") {
        std::fputs(usage, stdout);
        return 0;
    }
    if (cmd == "--version") {
        std::printf("mush %s (git %s)\n", version_string, git_hash);
        return 0;
    }
    if (cmd == "validate")
        return cmd_validate(args);
    if (cmd == "run")
        return cmd_run(args);
    if (cmd == "list")
        return cmd_list(args);
    if (cmd == "exchange")
        return cmd_exchange(args);
    if (cmd == "diagnose")
        return cmd_diagnose(args);
    if (cmd == "synth-experiment")
        return cmd_synth_experiment(args);
    throw InputError("unknown command '" + cmd + "'; commands: run, validate, list, exchange, diagnose, synth-experiment");
}
} // namespace
} // namespace mush::driver

int main(int argc, char** argv) {
    return mush::run_main("mush", mush::driver::body, argc, argv);
}

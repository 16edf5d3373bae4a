// mush-analyze: imaging analysis of radiograph sequences and simulations (DIC, X-ray intensity
// processing, radiograph synthesis, profiles). One subcommand per task; see --help.
#include "cli/subcommand.hpp"
#include "common/error.hpp"
#include "mush/version.hpp"

#include <cstdio>
#include <string>

namespace {

int body(int argc, char** argv) {
    using namespace mush::analysis::cli;
    SubcommandTable table;
    register_all_commands(table);
    const std::string first = argc > 1 ? argv[1] : "";
    if (first.empty() || first == "--help" || first == "-h" || first == "help") {
        std::printf("usage: mush-analyze COMMAND [ARGS] [--key=value ...]\n\ncommands:\n");
        for (const auto& c : table.all())
            std::printf("  %-10s %s\n", c.name.c_str(), c.synopsis.c_str());
        std::printf("\n`mush-analyze COMMAND --help` lists a command's options (SI units, px "
                    "for image sizes).\n");
        return first.empty() ? 2 : 0;
    }
    if (first == "--version") {
        std::printf("mush-analyze %s (git %s)\n", mush::version_string, mush::git_hash);
        return 0;
    }
    const Subcommand* c = table.find(first);
    if (!c) {
        std::string names;
        for (const auto& s : table.all())
            names += (names.empty() ? "" : ", ") + s.name;
        throw mush::InputError("unknown command '" + first + "'; expected one of: " + names);
    }
    std::string prog = "mush-analyze " + first;
    std::vector<char*> args{prog.data()};
    for (int i = 2; i < argc; ++i)
        args.push_back(argv[i]);
    return c->run(static_cast<int>(args.size()), args.data());
}

} // namespace

int main(int argc, char** argv) { return mush::run_main("mush-analyze", body, argc, argv); }

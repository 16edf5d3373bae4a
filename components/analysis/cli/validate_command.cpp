// mush-analyze validate [NAME...]: runs the imaging validation cases without the `mush` driver.
#include "cli/subcommand.hpp"
#include "validation/register.hpp"

#include <cstdio>

namespace mush::analysis::cli {
namespace {

int run_validate(int argc, char** argv) {
    std::vector<char*> rest;
    auto names = split_positionals(argc, argv, rest);
    Options opts("mush-analyze validate", "mush-analyze validate [CASE...] [--exact=true]");
    opts.flag("exact", false, "match case names exactly instead of by prefix");
    if (!parse_options(opts, rest))
        return 0;
    mush::validation::Registry reg;
    register_validation(reg);
    auto out = mush::validation::run(reg, names, opts.get_flag("exact"), true);
    std::printf("%s", mush::validation::table(out).c_str());
    bool pass = !out.empty();
    for (const auto& o : out)
        pass = pass && o.pass;
    return pass ? 0 : 1;
}

} // namespace

void register_validate_command(SubcommandTable& t) {
    t.add({"validate", "run the imaging validation cases (imaging.*)", run_validate});
}

} // namespace mush::analysis::cli

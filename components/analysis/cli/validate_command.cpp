// mush-analyze validate [NAME...]: runs the imaging validation cases without the `mush` driver.
#include "cli/subcommand.hpp"
#include "validation/register.hpp"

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
    if (opts.get_flag("exact"))
        names.push_back("--exact");
    return mush::validation::command(reg, names, "mush-analyze");
}

} // namespace

void register_validate_command(SubcommandTable& t) {
    t.add({"validate", "run the imaging validation cases (imaging.*)", run_validate});
}

} // namespace mush::analysis::cli

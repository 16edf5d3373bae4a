// The subcommands of mush-analyze: one registration line each.
#include "cli/subcommand.hpp"

namespace mush::analysis::cli {

void register_dic_command(SubcommandTable&);
void register_experiment_command(SubcommandTable&);
void register_paper_command(SubcommandTable&);
void register_paper_compare_command(SubcommandTable&);
void register_profile_command(SubcommandTable&);
void register_synth_command(SubcommandTable&);
void register_xip_command(SubcommandTable&);
void register_validate_command(SubcommandTable&);

void register_all_commands(SubcommandTable& t) {
    register_dic_command(t);
    register_experiment_command(t);
    register_paper_command(t);
    register_paper_compare_command(t);
    register_profile_command(t);
    register_synth_command(t);
    register_validate_command(t);
    register_xip_command(t);
}

} // namespace mush::analysis::cli

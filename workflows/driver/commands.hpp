#pragma once
// Subcommands of the `mush` driver; each takes the arguments after its name.
#include <string>
#include <vector>

namespace mush::driver {

int cmd_validate(const std::vector<std::string>& args);
int cmd_run(const std::vector<std::string>& args);
int cmd_list(const std::vector<std::string>& args);
int cmd_exchange(const std::vector<std::string>& args);
int cmd_diagnose(const std::vector<std::string>& args);
int cmd_synth_experiment(const std::vector<std::string>& args);

// The folder holding the shipped workflow INI files, and the folder of mush's executables.
std::string workflows_dir();
std::string bin_dir();

} // namespace mush::driver

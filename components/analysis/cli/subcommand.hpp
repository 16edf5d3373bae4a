#pragma once
// mush-analyze dispatches to subcommands. Each subcommand lives in its own file, which defines
// one `void register_<name>_command(SubcommandTable&)`; cli/commands.cpp calls each of those once
// (adding a subcommand = one file + one registration line there).
#include "common/options.hpp"

#include <string>
#include <vector>

namespace mush::analysis::cli {

// argv[0] is "mush-analyze NAME"; the rest are the subcommand's arguments.
using CommandFn = int (*)(int argc, char** argv);

struct Subcommand {
    std::string name;
    std::string synopsis; // one line for `mush-analyze --help`
    CommandFn run;
};

class SubcommandTable {
  public:
    void add(Subcommand c) { commands_.push_back(std::move(c)); }
    const Subcommand* find(const std::string& name) const;
    const std::vector<Subcommand>& all() const { return commands_; }

  private:
    std::vector<Subcommand> commands_;
};

void register_all_commands(SubcommandTable& t); // cli/commands.cpp

// Splits a subcommand's arguments into positional file names (not starting with "--", not the
// value of a preceding "--key", not an .ini file) and the rest, which mush::Options parses
// (options, their values, INI files). Returns the positionals; `rest` gets argv-style pointers.
std::vector<std::string> split_positionals(int argc, char** argv, std::vector<char*>& rest);

// Parses `rest` with `opts`. Returns false if --help/--version was printed.
bool parse_options(Options& opts, std::vector<char*>& rest);

} // namespace mush::analysis::cli

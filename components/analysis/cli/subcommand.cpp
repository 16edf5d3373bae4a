#include "cli/subcommand.hpp"

namespace mush::analysis::cli {

const Subcommand* SubcommandTable::find(const std::string& name) const {
    for (const auto& c : commands_)
        if (c.name == name)
            return &c;
    return nullptr;
}

std::vector<std::string> split_positionals(int argc, char** argv, std::vector<char*>& rest) {
    std::vector<std::string> pos;
    rest.clear();
    rest.push_back(argv[0]);
    for (int i = 1; i < argc; ++i) {
        const std::string a = argv[i];
        const bool option = a.rfind("--", 0) == 0 || a == "-h";
        const bool value_of_previous = i > 1 && std::string(argv[i - 1]).rfind("--", 0) == 0 &&
                                       std::string(argv[i - 1]).find('=') == std::string::npos &&
                                       std::string(argv[i - 1]) != "--help";
        const bool ini = a.size() > 4 && a.substr(a.size() - 4) == ".ini";
        if (!option && !value_of_previous && !ini)
            pos.push_back(a);
        else
            rest.push_back(argv[i]);
    }
    return pos;
}

bool parse_options(Options& opts, std::vector<char*>& rest) {
    return opts.parse(static_cast<int>(rest.size()), rest.data());
}

} // namespace mush::analysis::cli

#include "ini_split.hpp"

#include "common/error.hpp"

#include <fstream>
#include <sstream>

namespace mush::coupler {

namespace {
std::string trim(const std::string& s) {
    auto b = s.find_first_not_of(" \t\r");
    if (b == std::string::npos)
        return "";
    return s.substr(b, s.find_last_not_of(" \t\r") - b + 1);
}

std::string role_of(const std::string& key_or_section, const std::vector<std::string>& roles) {
    for (const auto& r : roles)
        if (key_or_section == r || key_or_section.rfind(r + ".", 0) == 0)
            return r;
    return "";
}
} // namespace

SplitConfig split_config(const std::vector<std::string>& files, const std::vector<std::string>& args,
                         const std::vector<std::string>& roles) {
    SplitConfig out;
    for (const auto& f : files) {
        std::ifstream in(f);
        if (!in)
            throw InputError("cannot read configuration file '" + f + "'");
        std::string line, role;
        std::map<std::string, std::ostringstream> parts;
        std::ostringstream own;
        while (std::getline(in, line)) {
            std::string t = trim(line);
            if (!t.empty() && t.front() == '[' && t.back() == ']')
                role = role_of(trim(t.substr(1, t.size() - 2)), roles);
            (role.empty() ? own : parts[role]) << line << "\n";
        }
        for (auto& [r, text] : parts)
            out.per_role[r] += "# from " + f + "\n" + text.str();
        out.own += own.str();
    }
    for (const auto& a : args) {
        if (a.rfind("--", 0) == 0) {
            std::string key = a.substr(2, a.find('=') == std::string::npos ? std::string::npos
                                                                           : a.find('=') - 2);
            std::string r = role_of(key, roles);
            if (!r.empty()) {
                out.role_overrides[r].push_back(a);
                continue;
            }
        }
        out.own_args.push_back(a);
    }
    return out;
}

} // namespace mush::coupler

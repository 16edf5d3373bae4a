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

// "dem", "dem.contact" and "dem:sample" belong to the role dem; the last is the component's own
// section "sample" (components may share section names such as [run], so a coupled INI writes
// them as [dem:run] and [lbm:run]). Returns the role and sets `local` to the component's name.
std::string role_of(const std::string& key_or_section, const std::vector<std::string>& roles,
                    std::string* local = nullptr) {
    for (const auto& r : roles) {
        if (key_or_section.rfind(r + ":", 0) == 0) {
            if (local)
                *local = key_or_section.substr(r.size() + 1);
            return r;
        }
        if (key_or_section == r || key_or_section.rfind(r + ".", 0) == 0) {
            if (local)
                *local = key_or_section;
            return r;
        }
    }
    return "";
}
} // namespace

SplitConfig split_config(const std::vector<std::string>& files,
                         const std::vector<std::string>& args,
                         const std::vector<std::string>& roles) {
    SplitConfig out;
    for (const auto& f : files) {
        std::ifstream in(f);
        if (!in)
            throw InputError("cannot read configuration file '" + f + "'");
        std::string line, role;
        bool skipping = false;
        std::map<std::string, std::ostringstream> parts;
        std::ostringstream own;
        while (std::getline(in, line)) {
            std::string t = trim(line);
            std::string local;
            if (!t.empty() && t.front() == '[' && t.back() == ']') {
                // [workflow] is the mush driver's (kind, description): not the coupler's.
                skipping = trim(t.substr(1, t.size() - 2)) == "workflow";
                if (skipping)
                    continue;
                role = role_of(trim(t.substr(1, t.size() - 2)), roles, &local);
                if (!role.empty()) {
                    parts[role] << "[" << local << "]\n";
                    continue;
                }
            }
            if (skipping)
                continue;
            (role.empty() ? own : parts[role]) << line << "\n";
        }
        for (auto& [r, text] : parts)
            out.per_role[r] += "# from " + f + "\n" + text.str();
        out.own += own.str();
    }
    for (const auto& a : args) {
        if (a.rfind("--", 0) == 0) {
            std::string key =
                a.substr(2, a.find('=') == std::string::npos ? std::string::npos : a.find('=') - 2);
            std::string local;
            std::string r = role_of(key, roles, &local);
            if (!r.empty()) {
                auto eq = a.find('=');
                out.role_overrides[r].push_back("--" + local +
                                                (eq == std::string::npos ? "" : a.substr(eq)));
                continue;
            }
        }
        out.own_args.push_back(a);
    }
    return out;
}

} // namespace mush::coupler

#include "common/ini_text.hpp"

#include "common/error.hpp"

#include <fstream>
#include <sstream>

namespace mush {

namespace {
std::string trim(const std::string& s) {
    const auto b = s.find_first_not_of(" \t\r");
    const auto e = s.find_last_not_of(" \t\r");
    return b == std::string::npos ? std::string() : s.substr(b, e - b + 1);
}
} // namespace

std::optional<std::string> ini_lookup(const std::string& text, const std::string& section,
                                      const std::string& key) {
    std::istringstream in(text);
    std::string line, current;
    std::optional<std::string> value;
    while (std::getline(in, line)) {
        const auto c = line.find_first_of("#;");
        line = trim(c == std::string::npos ? line : line.substr(0, c));
        if (line.empty())
            continue;
        if (line.front() == '[' && line.back() == ']') {
            current = trim(line.substr(1, line.size() - 2));
            continue;
        }
        const auto eq = line.find('=');
        if (eq != std::string::npos && current == section && trim(line.substr(0, eq)) == key)
            value = trim(line.substr(eq + 1));
    }
    return value;
}

std::optional<std::string> ini_lookup_file(const std::filesystem::path& path,
                                           const std::string& section, const std::string& key) {
    std::ifstream in(path);
    if (!in)
        return std::nullopt;
    std::ostringstream text;
    text << in.rdbuf();
    return ini_lookup(text.str(), section, key);
}

double ini_number(const std::string& text, const std::string& section, const std::string& key,
                  double fallback) {
    const auto v = ini_lookup(text, section, key);
    if (!v)
        return fallback;
    try {
        size_t used = 0;
        const double x = std::stod(*v, &used);
        if (used == v->size())
            return x;
    } catch (const std::exception&) {
    }
    throw InputError("[" + section + "] " + key + " = '" + *v + "' is not a number");
}

} // namespace mush

#include "options.hpp"

#include "error.hpp"
#include "mush/version.hpp"

#include <boost/program_options.hpp>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <sstream>

namespace po = boost::program_options;

namespace mush {

namespace {
std::string format_number(double v) {
    std::ostringstream os;
    os.precision(10);
    os << v;
    return os.str();
}
} // namespace

Options::Options(std::string program, std::string synopsis)
    : program_(std::move(program)), synopsis_(std::move(synopsis)) {}

Options::Spec& Options::declare(const std::string& key, Kind kind) {
    if (index_.count(key))
        throw std::logic_error("option declared twice: " + key);
    index_[key] = specs_.size();
    Spec s{};
    s.key = key;
    s.kind = kind;
    s.min = -std::numeric_limits<double>::infinity();
    s.max = std::numeric_limits<double>::infinity();
    s.source = "default";
    specs_.push_back(s);
    return specs_.back();
}

Options& Options::real(const std::string& key, double def, const std::string& unit,
                       const std::string& help, double min, double max, bool min_exclusive) {
    Spec& s = declare(key, Kind::Real);
    s.unit = unit;
    s.help = help;
    s.min = min;
    s.max = max;
    s.min_exclusive = min_exclusive;
    s.value = s.default_value = format_number(def);
    return *this;
}

Options& Options::integer(const std::string& key, long def, const std::string& unit,
                          const std::string& help, long min, long max) {
    Spec& s = declare(key, Kind::Integer);
    s.unit = unit;
    s.help = help;
    s.min = static_cast<double>(min);
    s.max = static_cast<double>(max);
    s.value = s.default_value = std::to_string(def);
    return *this;
}

Options& Options::text(const std::string& key, const std::string& def, const std::string& help,
                       std::vector<std::string> choices) {
    Spec& s = declare(key, Kind::Text);
    s.help = help;
    s.choices = std::move(choices);
    s.value = s.default_value = def;
    return *this;
}

Options& Options::flag(const std::string& key, bool def, const std::string& help) {
    Spec& s = declare(key, Kind::Flag);
    s.help = help;
    s.value = s.default_value = def ? "true" : "false";
    return *this;
}

void Options::assign(Spec& s, const std::string& raw, const std::string& source) {
    auto fail = [&](const std::string& expected) {
        throw InputError("option '" + s.key + "' = '" + raw + "' (" + source + "): expected " +
                         expected);
    };
    std::string value = raw;
    // "1" marks a dimensionless key in --help; in a message it would read as a number
    const std::string unit = s.unit == "1" ? std::string() : s.unit;
    switch (s.kind) {
    case Kind::Real: {
        const char* begin = value.c_str();
        char* end = nullptr;
        errno = 0;
        double v = std::strtod(begin, &end);
        if (end == begin || *end != '\0' || errno == ERANGE)
            fail("a number" + (unit.empty() ? std::string() : " in " + unit));
        if (!std::isfinite(v))
            fail("a finite number");
        bool below = s.min_exclusive ? v <= s.min : v < s.min;
        if (below || v > s.max) {
            std::string range;
            if (std::isfinite(s.min))
                range += (s.min_exclusive ? "> " : ">= ") + format_number(s.min);
            if (std::isfinite(s.max))
                range += std::string(range.empty() ? "" : " and ") + "<= " + format_number(s.max);
            fail("a value " + range + (unit.empty() ? "" : " " + unit));
        }
        break;
    }
    case Kind::Integer: {
        const char* begin = value.c_str();
        char* end = nullptr;
        errno = 0;
        long v = std::strtol(begin, &end, 10);
        if (end == begin || *end != '\0' || errno == ERANGE)
            fail("an integer" + (unit.empty() ? std::string() : " in " + unit));
        if (static_cast<double>(v) < s.min || static_cast<double>(v) > s.max)
            fail("an integer in [" + format_number(s.min) + ", " + format_number(s.max) + "]");
        break;
    }
    case Kind::Text:
        if (!s.choices.empty()) {
            bool ok = false;
            for (const auto& c : s.choices)
                ok = ok || c == value;
            if (!ok) {
                std::string list;
                for (const auto& c : s.choices)
                    list += (list.empty() ? "" : ", ") + c;
                fail("one of: " + list);
            }
        }
        break;
    case Kind::Flag:
        if (value == "1" || value == "true" || value == "yes" || value == "on")
            value = "true";
        else if (value == "0" || value == "false" || value == "no" || value == "off")
            value = "false";
        else
            fail("true or false");
        break;
    }
    s.value = value;
    s.source = source;
}

void Options::set(const std::string& key, const std::string& value, const std::string& source) {
    auto it = index_.find(key);
    if (it == index_.end())
        throw InputError("unknown option '" + key + "' (" + source + "); see " + program_ +
                         " --help for the keys");
    assign(specs_[it->second], value, source);
}

void Options::parse_file(const std::string& path) {
    std::ifstream in(path);
    if (!in)
        throw InputError("cannot read configuration file '" + path + "'");
    std::stringstream text;
    text << in.rdbuf();
    parse_text(text.str(), path);
    files_.push_back(path);
}

void Options::parse_text(const std::string& text, const std::string& path) {
    std::istringstream in(text);
    po::options_description desc;
    for (const auto& s : specs_)
        desc.add_options()(s.key.c_str(), po::value<std::string>());
    po::parsed_options parsed(&desc);
    try {
        parsed = po::parse_config_file(in, desc, false);
    } catch (const po::unknown_option& e) {
        throw InputError("file '" + path + "': unknown key '" + e.get_option_name() + "'; see " +
                         program_ + " --help for the keys");
    } catch (const po::invalid_config_file_syntax& e) {
        // Not e.what(): Boost substitutes %tokens% into its template until none is left, and a
        // line that itself holds "%invalid_line%" never ends (found by fuzz_ini).
        std::string line = e.tokens();
        if (line.size() > 80)
            line = line.substr(0, 80) + "...";
        throw InputError("file '" + path + "': the line '" + line + "' is not 'key = value', " +
                         "'[section]' or a '#' comment");
    } catch (const po::error& e) {
        throw InputError("file '" + path + "': " + e.what());
    }
    for (const auto& o : parsed.options) {
        if (o.value.size() != 1)
            throw InputError("file '" + path + "': key '" + o.string_key + "' has no value");
        set(o.string_key, o.value.front(), "file " + path);
    }
}

void Options::parse_args(const std::vector<std::string>& args) {
    std::vector<std::pair<std::string, std::string>> overrides;
    for (size_t i = 0; i < args.size(); ++i) {
        const std::string& a = args[i];
        if (a.rfind("--", 0) == 0) {
            std::string body = a.substr(2);
            auto eq = body.find('=');
            std::string key = body.substr(0, eq);
            std::string value;
            if (eq != std::string::npos) {
                value = body.substr(eq + 1);
            } else {
                auto it = index_.find(key);
                bool is_flag = it != index_.end() && specs_[it->second].kind == Kind::Flag;
                if (is_flag && (i + 1 >= args.size() || args[i + 1].rfind("--", 0) == 0)) {
                    value = "true";
                } else if (i + 1 < args.size() && args[i + 1].rfind("--", 0) == 0 &&
                           it != index_.end()) {
                    // `--out --dem.x=1`: the value was forgotten, and the next option would
                    // become it (a run directory named "--dem.x=1")
                    throw InputError("option '--" + key + "' needs a value; the next word, '" +
                                     args[i + 1] + "', is an option");
                } else if (i + 1 < args.size()) {
                    value = args[++i];
                } else {
                    throw InputError("option '--" + key + "' needs a value");
                }
            }
            overrides.emplace_back(key, value);
        } else {
            parse_file(a);
        }
    }
    // Command line wins over files whatever the order they were written in.
    for (const auto& [k, v] : overrides)
        set(k, v, "command line");
}

bool Options::parse(int argc, char** argv) {
    std::vector<std::string> args(argv + 1, argv + argc);
    for (const auto& a : args) {
        if (a == "--help" || a == "-h") {
            std::cout << help();
            return false;
        }
        if (a == "--version") {
            std::cout << program_ << " " << version_string << " (git " << git_hash << ")\n";
            return false;
        }
    }
    parse_args(args);
    return true;
}

const Options::Spec& Options::spec(const std::string& key, Kind kind) const {
    auto it = index_.find(key);
    if (it == index_.end())
        throw std::logic_error("option not declared: " + key);
    const Spec& s = specs_[it->second];
    if (s.kind != kind)
        throw std::logic_error("option read with the wrong type: " + key);
    return s;
}

double Options::get_real(const std::string& key) const {
    return std::strtod(spec(key, Kind::Real).value.c_str(), nullptr);
}
long Options::get_integer(const std::string& key) const {
    return std::strtol(spec(key, Kind::Integer).value.c_str(), nullptr, 10);
}
const std::string& Options::get_text(const std::string& key) const {
    return spec(key, Kind::Text).value;
}
bool Options::get_flag(const std::string& key) const {
    return spec(key, Kind::Flag).value == "true";
}
bool Options::has(const std::string& key) const {
    return index_.count(key) != 0;
}
bool Options::takes_value(const std::string& key) const {
    const auto it = index_.find(key);
    return it != index_.end() && specs_[it->second].kind != Kind::Flag;
}
const std::string& Options::source(const std::string& key) const {
    auto it = index_.find(key);
    if (it == index_.end())
        throw std::logic_error("option not declared: " + key);
    return specs_[it->second].source;
}

std::string Options::help() const {
    std::ostringstream os;
    os << "Usage: " << program_ << " [FILE.ini ...] [--section.key=value ...]\n"
       << synopsis_ << "\n\nEvery key may be set in an INI file ([section] key = value) or on the "
       << "command line as --section.key=value (the command line wins).\n"
       << "Units are SI.  --help prints this, --version the version and git hash.\n";
    std::string section = "\x01";
    for (const auto& s : specs_) {
        auto dot = s.key.find('.');
        std::string sec = dot == std::string::npos ? "" : s.key.substr(0, dot);
        if (sec != section) {
            section = sec;
            os << "\n[" << (sec.empty() ? "command line" : sec) << "]\n";
        }
        std::string lhs =
            "  --" + s.key + "=" + (s.default_value.empty() ? "\"\"" : s.default_value);
        os << lhs;
        if (lhs.size() < 40)
            os << std::string(40 - lhs.size(), ' ');
        else
            os << "\n" << std::string(40, ' ');
        os << "["
           << (s.unit.empty() ? (s.kind == Kind::Text || s.kind == Kind::Flag ? "-" : "1") : s.unit)
           << "] " << s.help;
        if (s.kind == Kind::Real || s.kind == Kind::Integer) {
            if (std::isfinite(s.min) && s.min > -9e18)
                os << " (" << (s.min_exclusive ? "> " : ">= ") << format_number(s.min) << ")";
            if (std::isfinite(s.max) && s.max < 9e18)
                os << " (<= " << format_number(s.max) << ")";
        }
        if (!s.choices.empty()) {
            os << " (one of:";
            for (const auto& c : s.choices)
                os << " " << c;
            os << ")";
        }
        os << "\n";
    }
    return os.str();
}

nlohmann::json Options::to_json() const {
    nlohmann::json j = nlohmann::json::object();
    for (const auto& s : specs_) {
        nlohmann::json v;
        switch (s.kind) {
        case Kind::Real: v = get_real(s.key); break;
        case Kind::Integer: v = get_integer(s.key); break;
        case Kind::Text: v = s.value; break;
        case Kind::Flag: v = s.value == "true"; break;
        }
        j[s.key] = {{"value", v}, {"unit", s.unit}, {"source", s.source}};
    }
    return j;
}

std::string Options::to_ini() const {
    std::ostringstream os;
    os << "# effective options of " << program_ << " " << version_string << " (git " << git_hash
       << ")\n";
    std::string section = "\x01";
    for (const auto& s : specs_) {
        auto dot = s.key.find('.');
        if (dot == std::string::npos)
            continue; // command-line-only switches are not part of the run's configuration
        std::string sec = s.key.substr(0, dot);
        if (sec != section) {
            section = sec;
            os << "\n[" << sec << "]\n";
        }
        os << s.key.substr(dot + 1) << " = " << s.value;
        if (!s.unit.empty())
            os << "  # " << s.unit;
        os << "\n";
    }
    return os.str();
}

} // namespace mush

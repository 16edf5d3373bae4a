#pragma once
// Run options: INI files read with Boost.Program_options, every key overridable on the command line
// as --section.key=value. Each key is declared once with its unit, default, help and allowed range,
// so --help is complete and every bad value is refused with the key, the value, where it came from
// and what is allowed.
#include <limits>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace mush {

class Options {
  public:
    Options(std::string program, std::string synopsis);

    // Declarations. Keys are "section.name" (INI [section] name=...) or a bare "name" for
    // command-line-only switches (such as "out"). Units are SI and printed in --help.
    Options& real(const std::string& key, double default_value, const std::string& unit,
                  const std::string& help, double min = -std::numeric_limits<double>::infinity(),
                  double max = std::numeric_limits<double>::infinity(), bool min_exclusive = false);
    Options& integer(const std::string& key, long default_value, const std::string& unit,
                     const std::string& help, long min = std::numeric_limits<long>::min(),
                     long max = std::numeric_limits<long>::max());
    Options& text(const std::string& key, const std::string& default_value, const std::string& help,
                  std::vector<std::string> choices = {});
    Options& flag(const std::string& key, bool default_value, const std::string& help);

    // Parses argv: positional arguments are INI files (read in order), then --key=value overrides.
    // Handles --help and --version itself: returns false when it printed one of them (exit 0).
    // Throws InputError on unknown keys, malformed or out-of-range values.
    bool parse(int argc, char** argv);
    void parse_args(const std::vector<std::string>& args);
    void parse_file(const std::string& path);
    // INI text that came from `source` (named in errors), e.g. one file's sections.
    void parse_text(const std::string& text, const std::string& source);
    // Sets one key as if given on the command line (used by drivers composing runs).
    void set(const std::string& key, const std::string& value, const std::string& source);

    double get_real(const std::string& key) const;
    long get_integer(const std::string& key) const;
    const std::string& get_text(const std::string& key) const;
    bool get_flag(const std::string& key) const;
    bool has(const std::string& key) const;
    // A declared key that is not a flag: `--key value` takes the next word as its value.
    bool takes_value(const std::string& key) const;
    // Where a key's value came from: "default", "file NAME" or "command line".
    const std::string& source(const std::string& key) const;
    const std::vector<std::string>& config_files() const { return files_; }

    std::string help() const;
    // Echo of every key with its value, unit and source, for summary.json.
    nlohmann::json to_json() const;
    // The effective options as an INI file that reproduces this run.
    std::string to_ini() const;

  private:
    enum class Kind { Real, Integer, Text, Flag };
    struct Spec {
        std::string key;
        Kind kind;
        std::string unit;
        std::string help;
        double min, max;
        bool min_exclusive;
        std::vector<std::string> choices;
        std::string value;
        std::string source;
        std::string default_value;
    };
    Spec& declare(const std::string& key, Kind kind);
    const Spec& spec(const std::string& key, Kind kind) const;
    void assign(Spec& s, const std::string& value, const std::string& source);

    std::string program_;
    std::string synopsis_;
    std::vector<Spec> specs_;
    std::map<std::string, size_t> index_;
    std::vector<std::string> files_;
};

} // namespace mush

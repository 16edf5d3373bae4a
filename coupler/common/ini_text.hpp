#pragma once
// One value out of an INI text, for code that reads a file another program wrote (a run's
// effective config.ini, a workflow handed to a child run) and needs a key or two from it, not
// the program's own options (those go through mush::Options). The rules are those of the INI
// files mush writes and reads: "[section]" headers, "key = value", text after '#' or ';' is a
// comment, the last occurrence of a key wins.
#include <filesystem>
#include <optional>
#include <string>

namespace mush {

// The value of `key` in `[section]` of `text`, trimmed; nullopt when the key is not there.
std::optional<std::string> ini_lookup(const std::string& text, const std::string& section,
                                      const std::string& key);

// The same from a file; nullopt also when the file cannot be read.
std::optional<std::string> ini_lookup_file(const std::filesystem::path& path,
                                           const std::string& section, const std::string& key);

// The number at `key` in `[section]` of `text`, or `fallback` when it is not there. A value that
// is not a number throws InputError naming the section, key and value.
double ini_number(const std::string& text, const std::string& section, const std::string& key,
                  double fallback);

} // namespace mush

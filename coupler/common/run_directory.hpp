#pragma once
// One directory per run. Every file lands under its final name by an atomic rename from a
// temporary name in the same directory, so a crash, a full disk or a kill never leaves a
// half-written file under a final name and never damages what was there before.
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <string_view>

namespace mush {

// Writes `content` to `final_path` via "<final>.partial-<pid>" + fsync + rename.
// Throws RuntimeFailure naming the path and the system error.
void write_file_atomic(const std::filesystem::path& final_path, std::string_view content);

// The JSON document in `file`: a summary, stamp or cache a run wrote. Throws InputError naming
// the file when it is missing, unreadable or not JSON, since a reader pointed at a directory
// without it was pointed at the wrong directory.
nlohmann::json read_json_file(const std::filesystem::path& file);

// A file being written under a temporary name. commit() renames it into place; destruction
// without commit() removes the temporary. Use for files written by libraries (HDF5, libtiff).
class AtomicFile {
  public:
    explicit AtomicFile(std::filesystem::path final_path);
    ~AtomicFile();
    AtomicFile(const AtomicFile&) = delete;
    AtomicFile& operator=(const AtomicFile&) = delete;
    const std::filesystem::path& temp_path() const { return temp_; }
    const std::filesystem::path& final_path() const { return final_; }
    void commit();

  private:
    std::filesystem::path final_;
    std::filesystem::path temp_;
    bool committed_ = false;
};

// Append-only log of a run. A log is a stream, not a document: it is appended and flushed line
// by line so that the story up to a crash survives (the one exception to the atomic rule).
class Log {
  public:
    Log() = default;
    explicit Log(const std::filesystem::path& path, bool echo_to_stderr = false);
    void line(const std::string& text);
    bool is_open() const { return out_.is_open(); }

  private:
    std::ofstream out_;
    bool echo_ = false;
};

class RunDirectory {
  public:
    // Creates the directory (and parents), checks that it is writable.
    explicit RunDirectory(std::filesystem::path dir, bool echo_log = false);
    const std::filesystem::path& path() const { return dir_; }
    std::filesystem::path file(const std::string& name) const { return dir_ / name; }
    void write_text(const std::string& name, std::string_view content) const;
    void write_json(const std::string& name, const nlohmann::json& j) const;
    Log& log() { return log_; }

  private:
    std::filesystem::path dir_;
    Log log_;
};

// The headline figures of a run, its configuration echo and wall times, as summary.json.
class Summary {
  public:
    nlohmann::json& figures() { return j_["figures"]; }
    void set(const std::string& key, const nlohmann::json& value) { j_["figures"][key] = value; }
    void config(const nlohmann::json& echo) { j_["config"] = echo; }
    void wall_time(const std::string& stage, double seconds) { j_["wall_s"][stage] = seconds; }
    void program(const std::string& name);
    void write(const RunDirectory& dir) const { dir.write_json("summary.json", j_); }
    const nlohmann::json& json() const { return j_; }

  private:
    nlohmann::json j_ = nlohmann::json::object();
};

// Seconds since an arbitrary epoch (steady clock).
double wall_seconds();

} // namespace mush

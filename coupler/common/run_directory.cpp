#include "run_directory.hpp"

#include "error.hpp"
#include "mush/version.hpp"

#include <cerrno>
#include <chrono>
#include <cstring>
#include <ctime>
#include <fcntl.h>
#include <iostream>
#include <unistd.h>

namespace mush {

namespace fs = std::filesystem;

namespace {
std::string sys_error(const std::string& what, const fs::path& p) {
    return what + " '" + p.string() + "': " + std::strerror(errno);
}

void fsync_directory(const fs::path& dir) {
    int fd = ::open(dir.empty() ? "." : dir.c_str(), O_RDONLY | O_DIRECTORY);
    if (fd >= 0) {
        ::fsync(fd);
        ::close(fd);
    }
}

fs::path temp_name(const fs::path& final_path) {
    return final_path.parent_path() /
           (final_path.filename().string() + ".partial-" + std::to_string(::getpid()));
}
} // namespace

void write_file_atomic(const fs::path& final_path, std::string_view content) {
    fs::path tmp = temp_name(final_path);
    int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
    if (fd < 0)
        throw RuntimeFailure(sys_error("cannot create", tmp));
    const char* p = content.data();
    size_t left = content.size();
    while (left > 0) {
        ssize_t w = ::write(fd, p, left);
        if (w < 0) {
            if (errno == EINTR)
                continue;
            std::string msg = sys_error("cannot write", final_path);
            ::close(fd);
            ::unlink(tmp.c_str());
            throw RuntimeFailure(msg);
        }
        p += w;
        left -= static_cast<size_t>(w);
    }
    if (::fsync(fd) != 0 || ::close(fd) != 0) {
        std::string msg = sys_error("cannot flush", final_path);
        ::unlink(tmp.c_str());
        throw RuntimeFailure(msg);
    }
    if (::rename(tmp.c_str(), final_path.c_str()) != 0) {
        std::string msg = sys_error("cannot rename into place", final_path);
        ::unlink(tmp.c_str());
        throw RuntimeFailure(msg);
    }
    fsync_directory(final_path.parent_path());
}

AtomicFile::AtomicFile(fs::path final_path)
    : final_(std::move(final_path)), temp_(temp_name(final_)) {}

AtomicFile::~AtomicFile() {
    if (!committed_) {
        std::error_code ec;
        fs::remove(temp_, ec);
    }
}

void AtomicFile::commit() {
    int fd = ::open(temp_.c_str(), O_RDONLY);
    if (fd >= 0) {
        int rc = ::fsync(fd);
        ::close(fd);
        if (rc != 0)
            throw RuntimeFailure(sys_error("cannot flush", final_));
    } else {
        throw RuntimeFailure(sys_error("cannot reopen temporary file for", final_));
    }
    if (::rename(temp_.c_str(), final_.c_str()) != 0)
        throw RuntimeFailure(sys_error("cannot rename into place", final_));
    committed_ = true;
    fsync_directory(final_.parent_path());
}

Log::Log(const fs::path& path, bool echo) : out_(path, std::ios::app), echo_(echo) {
    if (!out_)
        throw RuntimeFailure("cannot open log file '" + path.string() + "'");
}

void Log::line(const std::string& text) {
    std::time_t now = std::time(nullptr);
    char stamp[32];
    std::strftime(stamp, sizeof stamp, "%Y-%m-%dT%H:%M:%S", std::localtime(&now));
    if (out_.is_open()) {
        out_ << stamp << " " << text << "\n";
        out_.flush();
    }
    if (echo_ || !out_.is_open())
        std::cerr << text << "\n";
}

RunDirectory::RunDirectory(fs::path dir, bool echo_log) : dir_(std::move(dir)) {
    std::error_code ec;
    fs::create_directories(dir_, ec);
    if (ec)
        throw RuntimeFailure("cannot create run directory '" + dir_.string() +
                             "': " + ec.message());
    if (::access(dir_.c_str(), W_OK) != 0)
        throw RuntimeFailure(sys_error("run directory is not writable", dir_));
    log_ = Log(dir_ / "log.txt", echo_log);
}

void RunDirectory::write_text(const std::string& name, std::string_view content) const {
    write_file_atomic(dir_ / name, content);
}

nlohmann::json read_json_file(const fs::path& file) {
    std::ifstream in(file);
    if (!in)
        throw InputError("'" + file.string() + "' is missing or cannot be read");
    try {
        return nlohmann::json::parse(in);
    } catch (const std::exception& e) {
        throw InputError("'" + file.string() + "' is not valid JSON: " + e.what());
    }
}

void RunDirectory::write_json(const std::string& name, const nlohmann::json& j) const {
    write_text(name, j.dump(2) + "\n");
}

void Summary::program(const std::string& name) {
    j_["program"] = name;
    j_["version"] = version_string;
    j_["git"] = git_hash;
}

double wall_seconds() {
    using namespace std::chrono;
    return duration<double>(steady_clock::now().time_since_epoch()).count();
}

} // namespace mush

#include "run_support.hpp"

#include "common/error.hpp"
#include "common/h5io.hpp"
#include "common/run_directory.hpp"
#include "process.hpp"

#include <algorithm>
#include <cstdlib>
#include <sstream>
#include <unistd.h>

namespace fs = std::filesystem;

namespace mush::coupled {

fs::path bin_dir() {
    char buf[4096];
    ssize_t n = ::readlink("/proc/self/exe", buf, sizeof buf - 1);
    buf[n > 0 ? n : 0] = '\0';
    return fs::path(buf).parent_path();
}

std::string executable(const std::string& name) {
    if (name.find('/') != std::string::npos)
        return name;
    fs::path beside = bin_dir() / name;
    return ::access(beside.c_str(), X_OK) == 0 ? beside.string() : name;
}

fs::path case_directory(const std::string& case_name) {
    const char* env = std::getenv("MUSH_VALIDATION_DIR");
    fs::path dir = env && *env ? fs::path(env) / case_name
                               : fs::temp_directory_path() / "mush-validate" /
                                     (case_name + "-" + std::to_string(::getpid()));
    fs::remove_all(dir);
    fs::create_directories(dir);
    return dir;
}

void run_process(std::vector<std::string> argv, const fs::path& console, double timeout_s) {
    argv[0] = executable(argv[0]);
    std::string line;
    for (const auto& a : argv)
        line += a + " ";
    // Children inherit the environment: one OpenMP thread each, restored afterwards.
    const char* old = std::getenv("OMP_NUM_THREADS");
    const std::string saved = old ? old : "";
    ::setenv("OMP_NUM_THREADS", "1", 1);
    coupler::ChildProcess child("validation", argv, console.string());
    const bool ok = child.wait_exit(timeout_s);
    if (old)
        ::setenv("OMP_NUM_THREADS", saved.c_str(), 1);
    else
        ::unsetenv("OMP_NUM_THREADS");
    if (!ok) {
        const std::string how =
            child.running() ? "ran over " + std::to_string(timeout_s) + " s" : child.describe();
        child.stop();
        throw RuntimeFailure("'" + line + "' " + how + "; its last output (" + console.string() +
                             "):\n" + child.console_tail(12));
    }
}

// An output the case's executables were to write: when it is missing or cut, they failed, which
// is a runtime failure of the case, not a mistake in its input.
nlohmann::json read_json(const fs::path& file) {
    std::error_code ec;
    if (!fs::is_regular_file(file, ec))
        throw RuntimeFailure("expected output '" + file.string() + "' is missing");
    try {
        return read_json_file(file);
    } catch (const InputError& e) {
        throw RuntimeFailure(e.what());
    }
}

std::vector<fs::path> field_files(const fs::path& dir) {
    std::vector<fs::path> out;
    if (fs::is_directory(dir))
        for (const auto& e : fs::directory_iterator(dir)) {
            const std::string n = e.path().filename().string();
            if (n.rfind("fields_", 0) == 0 && e.path().extension() == ".h5")
                out.push_back(e.path());
        }
    std::sort(out.begin(), out.end()); // zero-padded step numbers sort as numbers
    return out;
}

RowProfiles read_row_profiles(const fs::path& file, double rho0) {
    h5::Handle f = h5::open_file(file);
    RowProfiles r;
    r.time_s = h5::read_attr_double(f, "time");
    std::vector<hsize_t> shape;
    const auto p = h5::read<double>(f, "pressure_change", &shape, 2);
    r.ny = shape[0];
    r.nx = shape[1];
    const auto rho = h5::read<double>(f, "density", nullptr, 2);
    const auto u = h5::read<double>(f, "velocity", nullptr, 3);
    const auto eps = h5::read<double>(f, "solid_fraction", nullptr, 2);
    const auto kind = h5::read<uint8_t>(f, "node_kind", nullptr, 2);
    r.pressure_Pa.assign(r.ny, 0.0);
    r.flux_y_m_per_s.assign(r.ny, 0.0);
    r.solid_fraction.assign(r.ny, 0.0);
    r.pore_pressure_Pa.assign(r.ny, 0.0);
    for (size_t y = 0; y < r.ny; ++y) {
        size_t count = 0;
        double liquid = 0;
        for (size_t x = 0; x < r.nx; ++x) {
            const size_t n = y * r.nx + x;
            if (kind[n] > 1) // solid zone or wall
                continue;
            r.pressure_Pa[y] += p[n];
            r.flux_y_m_per_s[y] += rho[n] * u[2 * n + 1] / rho0;
            r.solid_fraction[y] += eps[n];
            r.pore_pressure_Pa[y] += (1 - eps[n]) * p[n];
            liquid += 1 - eps[n];
            ++count;
        }
        if (liquid > 0)
            r.pore_pressure_Pa[y] /= liquid;
        if (count) {
            r.pressure_Pa[y] /= double(count);
            r.flux_y_m_per_s[y] /= double(count);
            r.solid_fraction[y] /= double(count);
        }
    }
    return r;
}

void write_table(const fs::path& file, const std::string& header,
                 const std::vector<std::vector<double>>& columns) {
    std::ostringstream out;
    out.precision(10);
    out << "# " << header << "\n";
    const size_t rows = columns.empty() ? 0 : columns[0].size();
    for (size_t i = 0; i < rows; ++i) {
        for (size_t c = 0; c < columns.size(); ++c)
            out << (c ? " " : "") << columns[c][i];
        out << "\n";
    }
    write_file_atomic(file, out.str());
}

} // namespace mush::coupled

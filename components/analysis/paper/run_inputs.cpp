#include "paper/run_inputs.hpp"

#include "common/error.hpp"
#include "common/ini_text.hpp"
#include "common/run_directory.hpp"

#include <algorithm>
#include <cctype>
#include <fstream>
#include <sstream>

namespace mush::analysis::paper {
namespace fs = std::filesystem;

const std::vector<double>& TimeSeries::at(const std::string& name) const {
    auto it = columns.find(name);
    if (it == columns.end())
        throw InputError("timeseries: no column '" + name + "'");
    return it->second;
}

double TimeSeries::interpolate(const std::string& xn, const std::string& yn, double x) const {
    const auto& xs = at(xn);
    const auto& ys = at(yn);
    if (xs.empty())
        throw InputError("timeseries: column '" + xn + "' is empty");
    if (x <= xs.front())
        return ys.front();
    if (x >= xs.back())
        return ys.back();
    const auto it = std::upper_bound(xs.begin(), xs.end(), x);
    const size_t k = size_t(it - xs.begin());
    const double x0 = xs[k - 1], x1 = xs[k];
    const double w = x1 > x0 ? (x - x0) / (x1 - x0) : 0;
    return ys[k - 1] + w * (ys[k] - ys[k - 1]);
}

std::vector<NumberedFile> numbered_files(const fs::path& dir, const std::string& prefix) {
    std::vector<NumberedFile> out;
    std::error_code ec;
    if (!fs::is_directory(dir, ec))
        return out;
    for (const auto& e : fs::directory_iterator(dir)) {
        const std::string n = e.path().filename().string();
        if (n.size() <= prefix.size() + 3 || n.rfind(prefix, 0) != 0 ||
            n.substr(n.size() - 3) != ".h5")
            continue;
        const std::string digits = n.substr(prefix.size(), n.size() - prefix.size() - 3);
        if (digits.empty() || !std::all_of(digits.begin(), digits.end(),
                                           [](unsigned char c) { return std::isdigit(c); }))
            continue;
        out.push_back({std::stol(digits), e.path()});
    }
    std::sort(out.begin(), out.end(),
              [](const NumberedFile& a, const NumberedFile& b) { return a.step < b.step; });
    return out;
}

TimeSeries read_csv_columns(const fs::path& path) {
    std::ifstream in(path);
    if (!in)
        throw InputError("cannot read '" + path.string() + "'");
    TimeSeries ts;
    std::string line;
    std::vector<std::string> names;
    if (!std::getline(in, line))
        throw InputError("'" + path.string() + "' is empty (expected a header of column names)");
    {
        std::stringstream ss(line);
        std::string n;
        while (std::getline(ss, n, ','))
            names.push_back(n);
    }
    for (const auto& n : names)
        ts.columns[n];
    long lineno = 1;
    double last_step = -1e300;
    while (std::getline(in, line)) {
        ++lineno;
        if (line.empty())
            continue;
        std::stringstream ss(line);
        std::string cell;
        std::vector<double> row;
        while (std::getline(ss, cell, ',')) {
            try {
                size_t used = 0;
                row.push_back(std::stod(cell, &used));
            } catch (const std::exception&) {
                throw InputError("'" + path.string() + "' line " + std::to_string(lineno) + ": '" +
                                 cell + "' is not a number");
            }
        }
        if (row.size() != names.size())
            throw InputError("'" + path.string() + "' line " + std::to_string(lineno) + ": " +
                             std::to_string(row.size()) + " values, header has " +
                             std::to_string(names.size()));
        // A restarted run may repeat its last row: keep the first column strictly increasing.
        if (row[0] <= last_step)
            continue;
        last_step = row[0];
        for (size_t k = 0; k < names.size(); ++k)
            ts.columns[names[k]].push_back(row[k]);
    }
    return ts;
}

std::string ini_value(const fs::path& path, const std::string& section, const std::string& key,
                      const std::string& fallback) {
    return ini_lookup_file(path, section, key).value_or(fallback);
}

RunInputs discover_run(const fs::path& run_dir) {
    RunInputs r;
    r.run_dir = run_dir;
    std::error_code ec;
    if (!fs::is_directory(run_dir, ec))
        throw InputError("run directory '" + run_dir.string() + "' does not exist");
    r.dem_dir = fs::is_directory(run_dir / "dem", ec) ? run_dir / "dem" : run_dir;
    if (fs::is_regular_file(r.dem_dir / "sample.h5", ec))
        r.sample = r.dem_dir / "sample.h5";
    r.snapshots = numbered_files(r.dem_dir, "snapshot_");
    if (fs::is_directory(run_dir / "lbm", ec)) {
        r.fields = numbered_files(run_dir / "lbm", "fields_");
        if (!r.fields.empty())
            r.lbm_dir = run_dir / "lbm";
    }
    if (fs::is_regular_file(r.dem_dir / "timeseries.csv", ec))
        r.timeseries = read_csv_columns(r.dem_dir / "timeseries.csv");
    auto figures_of = [](const fs::path& summary) {
        std::error_code e2;
        if (!fs::is_regular_file(summary, e2))
            return nlohmann::json::object();
        const nlohmann::json j = read_json_file(summary);
        return j.contains("figures") ? j["figures"] : nlohmann::json::object();
    };
    r.dem_figures = figures_of(r.dem_dir / "summary.json");
    // A shear run started from a sample made elsewhere (`mush run` stages: generate, then
    // shear with run.input = generate/sample.h5): take the sample and the generation's figures
    // (F0, packing fraction, void ratio) from there; the shear run's own figures win.
    if (r.sample.empty()) {
        const std::string input = ini_value(r.dem_dir / "config.ini", "run", "input", "");
        if (!input.empty() && fs::is_regular_file(input, ec)) {
            r.sample = input;
            auto gen = figures_of(fs::path(input).parent_path() / "summary.json");
            for (auto it = r.dem_figures.begin(); it != r.dem_figures.end(); ++it)
                if (it.key() != "grains" || !gen.contains("grains"))
                    gen[it.key()] = it.value();
            r.dem_figures = gen;
        }
    }
    if (r.sample.empty() && r.snapshots.empty())
        throw InputError("'" + run_dir.string() +
                         "' holds no DEM state: expected dem/sample.h5 or dem/snapshot_<step>.h5 "
                         "(a run directory of mush run / mush-couple / mush-dem)");
    const fs::path coupler = run_dir / "coupler.ini";
    try {
        r.lattice_origin_x = std::stod(ini_value(coupler, "lattice", "origin_x", "0"));
        r.lattice_origin_y = std::stod(ini_value(coupler, "lattice", "origin_y", "0"));
    } catch (const std::exception&) {
        throw InputError("'" + coupler.string() + "': [lattice] origin_x/origin_y is not a number");
    }
    return r;
}

} // namespace mush::analysis::paper

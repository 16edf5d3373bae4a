#include "plot.hpp"

#include "run_directory.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>

namespace mush {

std::string gnuplot_preamble(const std::string& name, int width, int height) {
    return "set terminal pngcairo size " + std::to_string(width) + "," + std::to_string(height) +
           " enhanced font 'DejaVu Sans,11'\nset output '" + name + ".png.partial'\nset grid\n";
}

std::string gnuplot_log_x_axis(double lo, double hi) {
    std::string out = "set logscale x\n";
    if (!(lo > 0) || !(hi >= lo) || !std::isfinite(hi))
        return out;
    const double margin = std::max(std::pow(hi / lo, 0.05), 1.05);
    const int e0 = int(std::floor(std::log10(lo))), e1 = int(std::floor(std::log10(hi)));
    std::string tics;
    for (int e = e0; e <= e1 + 1; ++e)
        for (int k = 1; k <= 9; ++k) {
            if (e1 > e0 && k != 1 && k != 2 && k != 5)
                continue;
            const double v = k * std::pow(10.0, e);
            if (v < lo / margin || v > hi * margin)
                continue;
            char b[96];
            std::snprintf(b, sizeof b, "%s'%d{/Symbol \\264}10^{%d}' %.3e",
                          tics.empty() ? "" : ", ", k, e, v);
            tics += b;
        }
    if (!tics.empty())
        out += "set xtics (" + tics + ")\n";
    char r[96];
    std::snprintf(r, sizeof r, "set xrange [%.6e:%.6e]\n", lo / margin, hi * margin);
    return out + r;
}

bool draw_plot(const std::filesystem::path& dir, const std::string& name, const std::string& script,
               std::string* why) {
    write_file_atomic(dir / (name + ".gp"), script + "\nunset output\n");
    std::string cmd = "cd '" + dir.string() + "' && gnuplot '" + name + ".gp' > /dev/null 2>&1";
    int rc = std::system(cmd.c_str());
    std::error_code ec;
    if (rc != 0) {
        std::filesystem::remove(dir / (name + ".png.partial"), ec);
        if (why)
            *why = "gnuplot failed (exit " + std::to_string(rc) + ") on " + name + ".gp";
        return false;
    }
    std::filesystem::rename(dir / (name + ".png.partial"), dir / (name + ".png"), ec);
    if (ec && why)
        *why = "cannot rename " + name + ".png: " + ec.message();
    return !ec;
}

} // namespace mush

#include "plot.hpp"

#include "run_directory.hpp"

#include <cstdlib>

namespace mush {

std::string gnuplot_preamble(const std::string& name, int width, int height) {
    return "set terminal pngcairo size " + std::to_string(width) + "," + std::to_string(height) +
           " enhanced font 'DejaVu Sans,11'\nset output '" + name + ".png.partial'\nset grid\n";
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

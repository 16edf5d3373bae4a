#include "cli/plot.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <sstream>

namespace mush::analysis::cli {

bool plot_map(RunDirectory& rd, const std::string& name, const Image& im, int step,
              const std::string& title, const std::string& cb, double px) {
    std::ostringstream d;
    const double scale = px > 0 ? px * 1e3 : 1.0; // mm
    for (int j = 0; j < im.height; j += step) {
        for (int i = 0; i < im.width; i += step) {
            const float v = im.at(i, j);
            d << i * scale << " " << j * scale << " ";
            if (std::isfinite(v))
                d << v << "\n";
            else
                d << "nan\n";
        }
        d << "\n";
    }
    rd.write_text(name + ".dat", d.str());
    std::ostringstream g;
    g << "set terminal pngcairo size 900,800\nset output '" << name << ".png'\n"
      << "set title '" << title << "'\nset xlabel '" << (px > 0 ? "x [mm]" : "x [px]")
      << "'\nset ylabel '" << (px > 0 ? "y [mm] (image rows down)" : "y [px]")
      << "'\nset autoscale fix\nset yrange [*:*] reverse\nset size ratio -1\nset cblabel '" << cb
      << "'\nset palette defined (0 'blue', 0.5 'white', 1 'red')\n"
      << "plot '" << name << ".dat' using 1:2:3 with image notitle\n";
    rd.write_text(name + ".gp", g.str());
    const std::string cmd = "cd '" + rd.path().string() + "' && gnuplot '" + name +
                            ".gp' > /dev/null 2>&1";
    const bool ok = std::system(cmd.c_str()) == 0;
    rd.log().line(ok ? "plotted " + name + ".png" : "gnuplot failed for " + name + ".gp");
    return ok;
}

} // namespace mush::analysis::cli

// mush-analyze profile DIC.csv --plate_x PX --plate_y PX --plate_displacement M
//                     [--compare DIC2.csv --compare_plate_displacement M] [--out DIR]
// The 1D relative displacement profile of Fig. 6 along the push plate's middle line and, with a
// second field (simulation vs experiment), the normalised error e_norm of Eq. 11.
#include "cli/subcommand.hpp"
#include "common/error.hpp"
#include "common/run_directory.hpp"
#include "profiles/displacement_profile.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <sstream>

namespace mush::analysis::cli {
namespace {

int run_profile(int argc, char** argv) {
    std::vector<char*> rest;
    auto pos = split_positionals(argc, argv, rest);
    Options o("mush-analyze profile",
              "mush-analyze profile DIC.csv --plate_x PX --plate_y PX --plate_displacement M "
              "[--compare DIC2.csv --compare_plate_displacement M] [--out DIR]\nRelative "
              "displacement profile delta(Y)/u_y ahead of the push plate (Fig. 6) and e_norm "
              "(Eq. 11) against a second field.");
    o.real("plate_x", 0, "px", "image column of the push plate's middle line", 0);
    o.real("plate_y", 0, "px", "image row of the push plate's top face", 0);
    o.integer("direction", -1, "1", "-1: the sample is above the plate (rows decrease)", -1, 1);
    o.real("plate_displacement", 0, "m", "push-plate displacement u_y of DIC.csv", 0);
    o.text("compare", "", "second DIC CSV (e.g. the simulation) for e_norm");
    o.real("compare_plate_displacement", 0, "m", "push-plate displacement of --compare", 0);
    o.real("pixel_size", 2.5e-6, "m", "pixel size", 0, 1, true);
    o.real("y1", 250e-6, "m", "nearest scan point Y1", 0);
    o.real("y2", 3000e-6, "m", "farthest scan point Y2", 0);
    o.real("dy", 1e-6, "m", "scan resolution", 0, 1, true);
    o.text("out", "profile_run", "run directory");
    if (!parse_options(o, rest))
        return 0;
    if (pos.size() != 1)
        throw InputError("profile needs one DIC CSV; got " + std::to_string(pos.size()));
    ProfileLine l;
    l.x_px = o.get_real("plate_x");
    l.y_plate_px = o.get_real("plate_y");
    l.direction = static_cast<int>(o.get_integer("direction"));
    l.pixel_size_m = o.get_real("pixel_size");
    l.y1_m = o.get_real("y1");
    l.y2_m = o.get_real("y2");
    l.dy_m = o.get_real("dy");
    const auto a = displacement_profile(read_dic_csv(pos[0]), l, o.get_real("plate_displacement"));
    DisplacementProfile b;
    const bool cmp = !o.get_text("compare").empty();
    if (cmp)
        b = displacement_profile(read_dic_csv(o.get_text("compare")), l,
                                 o.get_real("compare_plate_displacement"));
    RunDirectory rd(o.get_text("out"));
    std::ostringstream csv;
    csv << "Y_m,delta_m,relative" << (cmp ? ",compare_delta_m,compare_relative" : "") << "\n";
    const auto ra = a.relative();
    const auto rb = cmp ? b.relative() : std::vector<double>{};
    for (size_t i = 0; i < a.Y_m.size(); ++i) {
        csv << a.Y_m[i] << "," << a.delta_m[i] << "," << ra[i];
        if (cmp)
            csv << "," << b.delta_m[i] << "," << rb[i];
        csv << "\n";
    }
    rd.write_text("profile.csv", csv.str());
    std::string gp = "set terminal pngcairo size 800,600\nset output 'profile.png'\nset datafile "
                     "separator ','\nset xlabel 'distance ahead of the push plate Y [mm]'\nset "
                     "ylabel 'relative displacement delta / u_y'\nplot 'profile.csv' every ::1 "
                     "using ($1*1e3):3 with lines title '" +
                     pos[0] + "'";
    if (cmp)
        gp += ", '' every ::1 using ($1*1e3):5 with lines title '" + o.get_text("compare") + "'";
    rd.write_text("profile.gp", gp + "\n");
    std::system(("cd '" + rd.path().string() + "' && gnuplot profile.gp > /dev/null 2>&1").c_str());
    Summary sum;
    sum.program("mush-analyze profile");
    sum.config(o.to_json());
    double en = NAN;
    if (cmp) {
        en = e_norm(a, b);
        sum.set("e_norm_percent", en);
    }
    sum.write(rd);
    std::printf("profile of %s along x = %.1f px from row %.1f: %zu scan points%s\nwrote %s/ "
                "(profile.csv, profile.gp, profile.png, summary.json)\n",
                pos[0].c_str(), l.x_px, l.y_plate_px, a.Y_m.size(),
                cmp ? (", e_norm = " + std::to_string(en) + " %").c_str() : "",
                o.get_text("out").c_str());
    return 0;
}

} // namespace

void register_profile_command(SubcommandTable& t) {
    t.add({"profile", "1D relative displacement profile (Fig. 6) and e_norm (Eq. 11)",
           run_profile});
}

} // namespace mush::analysis::cli

#include "paper/paper_compare.hpp"

#include <cctype>

#include "common/error.hpp"
#include "common/plot.hpp"
#include "common/run_directory.hpp"
#include "paper/critical_state_fit.hpp"

#include <gsl/gsl_interp.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iomanip>
#include <sstream>

namespace mush::analysis::paper {
namespace fs = std::filesystem;

AnalysedRun load_analysed_run(const fs::path& dir, const std::string& name) {
    AnalysedRun r;
    r.name = name;
    std::error_code ec;
    if (fs::is_regular_file(dir / "summary.json", ec) &&
        fs::is_regular_file(dir / "dem_series.dat", ec))
        r.analysis = dir;
    else if (fs::is_regular_file(dir / "analysis" / "summary.json", ec))
        r.analysis = dir / "analysis";
    else
        throw InputError("'" + dir.string() +
                         "' is not an analysed run: no summary.json + dem_series.dat there or in "
                         "analysis/ (run `mush-analyze paper " +
                         dir.string() + "` first)");
    const nlohmann::json j = read_json_file(r.analysis / "summary.json");
    if (!j.contains("figures") || !j["figures"].contains("q_convention"))
        throw InputError("'" + (r.analysis / "summary.json").string() +
                         "' was not written by mush-analyze paper (no figures.q_convention)");
    r.figures = j["figures"];
    return r;
}

namespace {

std::string cell(const nlohmann::json& f, const char* key, int prec = 4) {
    if (!f.contains(key) || f[key].is_null())
        return "n/a";
    const auto& v = f[key];
    if (v.is_number_integer())
        return std::to_string(v.get<long>());
    if (!v.is_number())
        return v.dump();
    std::ostringstream o;
    o << std::setprecision(prec) << v.get<double>();
    return o.str();
}

double get(const nlohmann::json& f, const char* key) {
    return f.contains(key) && f[key].is_number() ? f[key].get<double>() : NAN;
}

void copy_data(const AnalysedRun& r, const std::string& file, RunDirectory& rd,
               const std::string& as) {
    std::error_code ec;
    if (fs::is_regular_file(r.analysis / file, ec))
        fs::copy_file(r.analysis / file, rd.file(as), fs::copy_options::overwrite_existing, ec);
}

} // namespace

std::string compare_table(const std::vector<AnalysedRun>& runs) {
    std::ostringstream t;
    t << "| run | grains | e0 | f_pk0 | F0 [N] | peak plate stress [N/m] | at u_y/d | peak beyond "
         "1 d [N/m] | at u_y/d | 0.5 d mean peak [N/m] | at u_y/d | last d / peak | softens | "
         "eps_vol final | mean dp final [Pa] | peak q black [N/m] | peak q blue [N/m] | M fit | "
         "q/p' cv | M black | M blue | final u_y/d |\n|---|---|---|---|---|---|---|---|---|---|---|"
         "---|---|---|---|---|---|---|---|---|---|---|\n";
    for (const auto& r : runs) {
        const auto& f = r.figures;
        t << "| " << r.name << " | " << cell(f, "grains") << " | " << cell(f, "e0") << " | "
          << cell(f, "f_pk0") << " | " << cell(f, "F0") << " | " << cell(f, "peak_plate_stress")
          << " | " << cell(f, "peak_plate_stress_at_d", 3) << " | "
          << cell(f, "peak_plate_stress_beyond_1d") << " | "
          << cell(f, "peak_plate_stress_beyond_1d_at_d", 3) << " | "
          << cell(f, "plate_stress_running_peak") << " | "
          << cell(f, "plate_stress_running_peak_at_d", 3) << " | "
          << cell(f, "plate_stress_last_d_over_peak", 2) << " | " << cell(f, "plate_stress_softens")
          << " | " << cell(f, "eps_vol_final")
          << " | " << cell(f, "mean_dp_final_Pa") << " | " << cell(f, "peak_q_black") << " | "
          << cell(f, "peak_q_blue") << " | " << cell(f, "M_fit") << " | "
          << cell(f, "M_fit_ratio_cv", 2) << " | " << cell(f, "M_fit_black", 3) << " | "
          << cell(f, "M_fit_blue", 3) << " | " << cell(f, "final_u_over_d", 3) << " |\n";
    }
    return t.str();
}

std::vector<std::string> run_labels(const std::vector<std::string>& dirs,
                                    const std::vector<std::string>& names) {
    if (!names.empty() && names.size() != dirs.size())
        throw InputError("--names has " + std::to_string(names.size()) + " labels for " +
                         std::to_string(dirs.size()) + " directories");
    std::vector<std::string> labels;
    for (size_t k = 0; k < dirs.size(); ++k) {
        std::string label;
        if (!names.empty()) {
            label = names[k];
        } else {
            fs::path p = fs::path(dirs[k]).lexically_normal();
            if (p.filename().empty()) // "RUN/analyse/"
                p = p.parent_path();
            label = p.filename().string();
            if (label == "analysis" || label == "analyse")
                label = p.parent_path().filename().string();
        }
        if (label.empty() || label == "." || label == "..")
            label = "run" + std::to_string(k + 1);
        for (char& c : label)
            if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '_' || c == '.'))
                c = '_';
        for (size_t q = 0; q < labels.size(); ++q)
            if (labels[q] == label)
                throw InputError("paper-compare: '" + dirs[q] + "' and '" + dirs[k] +
                                 "' are both labelled '" + label +
                                 "' (their data files and plot series would overwrite each "
                                 "other); give each its own label with --names=A,B,...");
        labels.push_back(label);
    }
    return labels;
}

nlohmann::json compare_runs(const std::vector<AnalysedRun>& runs, RunDirectory& rd) {
    if (runs.empty())
        throw InputError("paper-compare needs at least one analysed run");
    // q in the runs' own convention (figures.q_convention, "q = s1 - s2" or "q = (s1 - s2)/2"):
    // the plot's q must be the one their M and the paper's 0.428 (a deviator) are in.
    const auto deviator = [](const AnalysedRun& r) {
        return r.figures.value("q_convention", "").rfind("q = s1 - s2", 0) == 0;
    };
    const bool dev = deviator(runs[0]);
    for (const auto& r : runs)
        if (deviator(r) != dev)
            throw InputError("paper-compare: '" + runs[0].analysis.string() + "' and '" +
                             r.analysis.string() +
                             "' were analysed with different q conventions; analyse both with "
                             "the same --paper.q_convention");
    std::string a, b, c, qp, eu;
    std::vector<double> p, e;
    std::ostringstream finals;
    finals << "# run p_N_per_m e circle (final states)\n";
    bool any_liquid = false;
    for (size_t k = 0; k < runs.size(); ++k) {
        const auto& r = runs[k];
        const std::string n = r.name;
        copy_data(r, "plate_stress.dat", rd, n + "_plate_stress.dat");
        copy_data(r, "dem_series.dat", rd, n + "_dem_series.dat");
        const std::string sep = k ? ", " : "plot ";
        a += sep + "'" + n + "_plate_stress.dat' u 1:2 w l lw 2 t '" + n + "'";
        b += sep + "'" + n + "_dem_series.dat' u 4:9 w lp pt 7 lw 2 t '" + n + "'";
        qp += sep + "'" + n + "_dem_series.dat' u " + (dev ? "12:14" : "12:13") + " w lp pt 7 t '" +
              n + " black', '' u " + (dev ? "20:22" : "20:21") + " w lp pt 6 dt 2 t '" + n +
              " blue'";
        eu += sep + "'" + n + "_dem_series.dat' u 4:15 w lp pt 7 t '" + n +
              " black', '' u 4:23 w lp pt 6 dt 2 t '" + n + " blue'";
        std::error_code ec;
        if (fs::is_regular_file(r.analysis / "liquid_series.dat", ec)) {
            copy_data(r, "liquid_series.dat", rd, n + "_liquid_series.dat");
            c += std::string(any_liquid ? ", " : "plot ") + "'" + n +
                 "_liquid_series.dat' u 4:5 w lp pt 7 lw 2 t '" + n + "'";
            any_liquid = true;
        }
        for (const char* circ : {"black", "blue"}) {
            const double pp = get(r.figures, (std::string("final_p_") + circ).c_str());
            const double ee = get(r.figures, (std::string("final_e_") + circ).c_str());
            if (std::isfinite(pp) && std::isfinite(ee) && pp > 0) {
                p.push_back(pp);
                e.push_back(ee);
                finals << n << ' ' << std::setprecision(10) << pp << ' ' << ee << ' ' << circ
                       << '\n';
            }
        }
    }
    rd.write_text("final_states.dat", finals.str());
    auto draw = [&](const std::string& name, const std::string& body) {
        std::string why;
        if (!draw_plot(rd.path(), name, gnuplot_preamble(name) + body, &why))
            rd.log().line("plot " + name + " not drawn: " + why);
    };
    draw("compare_fig13a_plate_stress", "set xlabel 'u_y / d'\nset ylabel 'push-plate normal "
                                        "stress [N/m]'\n" +
                                            a + "\n");
    draw("compare_fig13b_volumetric_strain",
         "set xlabel 'u_y / d'\nset ylabel '{/Symbol e}_{vol} = ln(A_{def}/A)'\n" + b + "\n");
    if (any_liquid)
        draw("compare_fig13c_mean_dp",
             "set xlabel 'u_y / d'\nset ylabel 'mean liquid pressure change [Pa]'\n" + c + "\n");
    // The paper's M = 0.428 is of the deviator (docs/analysis-paper.md): half of it in the
    // Mohr-radius convention.
    draw("compare_fig13ef_q_p", std::string("set xlabel \"p' [N/m]\"\nset ylabel '") +
                                    (dev ? "q = s_1 - s_2" : "q = (s_1 - s_2)/2") +
                                    " [N/m]'\nset key left top\n" + qp + ", x*" +
                                    (dev ? "0.428" : "0.214") +
                                    " w l dt 3 lc rgb 'gray40' t 'paper M = 0.428 (q = s_1 - "
                                    "s_2)'\n");
    draw("compare_fig13gh_e_u", "set xlabel 'u_y / d'\nset ylabel 'void ratio e'\n" + eu + "\n");
    nlohmann::json fig;
    fig["runs"] = nlohmann::json::array();
    for (const auto& r : runs)
        fig["runs"].push_back({{"name", r.name}, {"analysis", r.analysis.string()}});
    std::string line;
    if (p.size() >= 2) {
        const auto f = fit_critical_state_line(p, e);
        fig["csl_gamma"] = f.gamma;
        fig["csl_lambda"] = f.lambda;
        fig["csl_r2"] = f.r2;
        fig["csl_points"] = f.points;
        std::ostringstream o;
        o << std::setprecision(10) << ", " << f.gamma << " - " << f.lambda
          << "*log(x) w l lw 2 dt 2 lc rgb 'red' t 'CSL e = " << std::setprecision(4) << f.gamma
          << " - " << f.lambda << " ln p'''";
        line = o.str();
    } else {
        fig["csl_gamma"] = nullptr;
        fig["csl_lambda"] = nullptr;
        fig["csl_note"] = "fewer than 2 final states with p' > 0: no line fitted";
    }
    double p_lo = HUGE_VAL, p_hi = 0;
    for (const double v : p)
        if (v > 0 && std::isfinite(v)) {
            p_lo = std::min(p_lo, v);
            p_hi = std::max(p_hi, v);
        }
    std::string pts;
    for (size_t k = 0; k < runs.size(); ++k)
        pts += std::string(k ? ", " : "plot ") + "'final_states.dat' u (strcol(1) eq '" +
               runs[k].name + "' ? $2 : NaN):3 w p pt 7 ps 1.5 t '" + runs[k].name + "'";
    draw("compare_fig13ij_e_logp",
         gnuplot_log_x_axis(p_lo, p_hi) +
             "set xlabel \"p' [N/m]\"\nset ylabel 'void ratio e (final, black and blue "
             "circles)'\n" +
             pts + line + "\n");
    fig["q_convention"] = runs[0].figures.value("q_convention", "");
    std::ostringstream md;
    md << "# Paper analysis: comparison of " << runs.size() << " runs\n\n" << compare_table(runs);
    if (fig.contains("csl_lambda") && !fig["csl_lambda"].is_null())
        md << "\nCritical state line across the runs (final black and blue circles, least "
              "squares): e = "
           << fig["csl_gamma"].get<double>() << " - " << fig["csl_lambda"].get<double>()
           << " ln p' (p' in N/m), R^2 = " << fig["csl_r2"].get<double>() << ", "
           << fig["csl_points"].get<int>() << " points.\n";
    md << "\nq convention: " << fig["q_convention"].get<std::string>() << "\n";
    rd.write_text("compare.md", md.str());
    Summary s;
    s.program("mush-analyze paper-compare");
    for (auto it = fig.begin(); it != fig.end(); ++it)
        s.set(it.key(), it.value());
    s.write(rd);
    return fig;
}

namespace {

struct Curve {
    std::vector<double> x, y;
};

// Columns xcol, ycol (1-based) of a whitespace data file, '#' lines skipped, x increasing (a
// repeated x keeps its last value; non-finite values are dropped).
Curve read_curve(const fs::path& file, int xcol, int ycol) {
    Curve c;
    std::ifstream in(file);
    if (!in)
        return c;
    std::string line;
    while (std::getline(in, line)) {
        if (line.empty() || line[0] == '#')
            continue;
        std::istringstream ls(line);
        std::vector<double> v;
        std::string tok;
        while (ls >> tok) {
            try {
                v.push_back(std::stod(tok));
            } catch (const std::exception&) {
                v.push_back(NAN);
            }
        }
        if (static_cast<int>(v.size()) < std::max(xcol, ycol))
            continue;
        const double x = v[static_cast<size_t>(xcol - 1)], y = v[static_cast<size_t>(ycol - 1)];
        if (!std::isfinite(x) || !std::isfinite(y))
            continue;
        if (!c.x.empty() && x <= c.x.back()) {
            if (x == c.x.back())
                c.y.back() = y;
            continue;
        }
        c.x.push_back(x);
        c.y.push_back(y);
    }
    return c;
}

// Running mean over a window of `width` in x (centred), on the curve's own points.
std::vector<double> smooth(const Curve& c, double width) {
    std::vector<double> out(c.x.size());
    size_t lo = 0, hi = 0;
    double sum = 0;
    for (size_t i = 0; i < c.x.size(); ++i) {
        while (hi < c.x.size() && c.x[hi] <= c.x[i] + width / 2)
            sum += c.y[hi++];
        while (c.x[lo] < c.x[i] - width / 2)
            sum -= c.y[lo++];
        out[i] = sum / double(hi - lo);
    }
    return out;
}

// b at the points xs (inside b's range), linear interpolation (GSL).
std::vector<double> interpolate(const Curve& b, const std::vector<double>& xs) {
    std::vector<double> out(xs.size(), NAN);
    if (b.x.size() < 2)
        return out;
    gsl_interp* it = gsl_interp_alloc(gsl_interp_linear, b.x.size());
    gsl_interp_accel* acc = gsl_interp_accel_alloc();
    gsl_interp_init(it, b.x.data(), b.y.data(), b.x.size());
    for (size_t i = 0; i < xs.size(); ++i)
        out[i] = gsl_interp_eval(it, b.x.data(), b.y.data(), xs[i], acc);
    gsl_interp_accel_free(acc);
    gsl_interp_free(it);
    return out;
}

struct Quantity {
    const char* key;   // summary key and file suffix
    const char* file;  // analysis data file
    int xcol, ycol;    // 1-based
    const char* label; // y axis
};
constexpr Quantity quantities[] = {
    {"plate_stress", "plate_stress.dat", 1, 2, "push-plate normal stress [N/m]"},
    {"eps_vol", "dem_series.dat", 4, 9, "{/Symbol e}_{vol} = ln(A_{def}/A)"},
    {"mean_dp", "liquid_series.dat", 4, 5, "mean liquid pressure change [Pa]"},
};

} // namespace

nlohmann::json difference_runs(const AnalysedRun& a, const AnalysedRun& b, RunDirectory& rd) {
    nlohmann::json metrics = nlohmann::json::object();
    std::string top, bottom;
    int panels = 0;
    for (const Quantity& q : quantities) {
        const Curve ca = read_curve(a.analysis / q.file, q.xcol, q.ycol);
        const Curve cb = read_curve(b.analysis / q.file, q.xcol, q.ycol);
        if (ca.x.size() < 2 || cb.x.size() < 2) {
            metrics[q.key] = {{"note", std::string("fewer than 2 points in ") + q.file +
                                           " of one run: not compared"}};
            continue;
        }
        const double lo = std::max(ca.x.front(), cb.x.front());
        const double hi = std::min(ca.x.back(), cb.x.back());
        std::vector<double> xs, ya;
        const bool noisy = std::string(q.key) == "plate_stress";
        const std::vector<double> sa = smooth(ca, 0.5);
        Curve cbs{cb.x, smooth(cb, 0.5)};
        std::vector<double> ya_s;
        for (size_t i = 0; i < ca.x.size(); ++i)
            if (ca.x[i] >= lo && ca.x[i] <= hi) {
                xs.push_back(ca.x[i]);
                ya.push_back(ca.y[i]);
                ya_s.push_back(sa[i]);
            }
        if (xs.empty())
            continue;
        const std::vector<double> yb = interpolate(cb, xs);
        const std::vector<double> yb_s = interpolate(cbs, xs);
        std::ostringstream dat;
        dat << "# " << q.key << ": u_over_d " << a.name << ' ' << b.name << ' ' << b.name << "-"
            << a.name << (noisy ? " (then the same smoothed over 0.5 d)" : "") << "\n"
            << std::setprecision(10);
        double s2 = 0, a2 = 0, mx = 0, s2s = 0;
        for (size_t i = 0; i < xs.size(); ++i) {
            const double d = yb[i] - ya[i];
            s2 += d * d;
            a2 += ya[i] * ya[i];
            mx = std::max(mx, std::abs(d));
            s2s += (yb_s[i] - ya_s[i]) * (yb_s[i] - ya_s[i]);
            dat << xs[i] << ' ' << ya[i] << ' ' << yb[i] << ' ' << d;
            if (noisy)
                dat << ' ' << ya_s[i] << ' ' << yb_s[i] << ' ' << yb_s[i] - ya_s[i];
            dat << '\n';
        }
        const double np = double(xs.size());
        const std::string file = std::string("difference_") + q.key + ".dat";
        rd.write_text(file, dat.str());
        nlohmann::json m = {{"points", xs.size()},
                            {"u_over_d_range", {lo, hi}},
                            {"rms_difference", std::sqrt(s2 / np)},
                            {"max_abs_difference", mx},
                            {"rms_" + a.name, std::sqrt(a2 / np)},
                            {"final_" + a.name, ya.back()},
                            {"final_" + b.name, yb.back()},
                            {"mean_" + a.name, 0.0},
                            {"mean_" + b.name, 0.0}};
        double ma = 0, mb = 0;
        for (size_t i = 0; i < xs.size(); ++i) {
            ma += ya[i] / np;
            mb += yb[i] / np;
        }
        m["mean_" + a.name] = ma;
        m["mean_" + b.name] = mb;
        if (noisy)
            m["rms_difference_smoothed_0.5d"] = std::sqrt(s2s / np);
        metrics[q.key] = m;
        ++panels;
        const std::string cols = noisy ? "5" : "2", colb = noisy ? "6" : "3",
                          cold = noisy ? "7" : "4";
        top += "set title '" + std::string(q.key) +
               "' noenhanced\nset xlabel 'u_y / d'\nset ylabel '" + q.label + "'\nplot '" + file +
               "' u 1:2 w l lc rgb '#9ecae1' t '" + a.name +
               "', '' u 1:3 w l lc rgb '#fdae6b' t '" + b.name + "'" +
               (noisy ? ", '' u 1:" + cols + " w l lw 2 lc rgb '#08519c' t '" + a.name +
                            " (0.5 d mean)', '' u 1:" + colb + " w l lw 2 lc rgb '#a63603' t '" +
                            b.name + " (0.5 d mean)'"
                      : std::string()) +
               "\n";
        bottom += "set title '" + std::string(q.key) + ": " + b.name + " - " + a.name +
                  "' noenhanced\nset xlabel 'u_y / d'\nset ylabel 'difference'\nplot '" + file +
                  (noisy ? "' u 1:4 w l lc rgb 'gray50' t 'raw', '' u 1:" + cold +
                               " w l lw 2 lc rgb 'black' t '0.5 d mean'"
                         : std::string("' u 1:4 w lp pt 7 lw 2 lc rgb 'black' notitle")) +
                  ", 0 w l dt 2 lc rgb 'gray30' notitle\n";
    }
    if (panels > 0) {
        // the top row (curves) is drawn first, the bottom row (differences) after it
        const std::string script = gnuplot_preamble("difference", 500 * panels, 800) +
                                   "set multiplot layout 2," + std::to_string(panels) +
                                   " rowsfirst\nset key top left\n" + top + bottom +
                                   "unset multiplot\n";
        std::string why;
        if (!draw_plot(rd.path(), "difference", script, &why))
            rd.log().line("plot difference not drawn: " + why);
    }
    return metrics;
}

std::string difference_table(const AnalysedRun& a, const AnalysedRun& b,
                             const nlohmann::json& metrics) {
    std::ostringstream t;
    t << std::setprecision(4) << "\n## " << b.name << " - " << a.name << " (on " << a.name
      << "'s points, " << b.name << " interpolated)\n\n| quantity | points | "
      << "final " << a.name << " | final " << b.name << " | mean " << a.name << " | mean " << b.name
      << " | rms difference | max abs difference | rms of " << a.name
      << " | rms difference, 0.5 d means |\n|---|---|---|---|---|---|---|---|---|---|\n";
    for (const Quantity& q : quantities) {
        if (!metrics.contains(q.key) || !metrics[q.key].contains("points"))
            continue;
        const auto& m = metrics[q.key];
        t << "| " << q.key << " | " << m["points"].get<size_t>() << " | "
          << m["final_" + a.name].get<double>() << " | " << m["final_" + b.name].get<double>()
          << " | " << m["mean_" + a.name].get<double>() << " | "
          << m["mean_" + b.name].get<double>() << " | " << m["rms_difference"].get<double>()
          << " | " << m["max_abs_difference"].get<double>() << " | "
          << m["rms_" + a.name].get<double>() << " | "
          << (m.contains("rms_difference_smoothed_0.5d")
                  ? std::to_string(m["rms_difference_smoothed_0.5d"].get<double>())
                  : std::string("-"))
          << " |\n";
    }
    return t.str();
}

} // namespace mush::analysis::paper

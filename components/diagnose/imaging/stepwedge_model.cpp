#include "imaging/stepwedge_model.hpp"

#include "common/error.hpp"
#include "common/plot.hpp"
#include "common/run_directory.hpp"
#include "common/text.hpp"
#include "imaging/black_body_background.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <sstream>

namespace mush::diagnose::imaging {

using analysis::Image;

namespace {

std::string num(double v, const char* f = "%.5g") {
    char b[64];
    std::snprintf(b, sizeof b, f, v);
    return b;
}

// a / b over the pixels as the ratio of their sums. (The mean of per-pixel ratios reads high
// by the reference's relative variance, E[a/b] ~ (a/b)(1 + var b / b^2): -ln T low by 2-8e-4
// on the 20 s set, 0.15-0.55 of the replicate noise, and by less on the 60 s one; a review in
// session 29 measured it on the data.)
double ratio_of_sums(const Image& a, const Image& b, const std::vector<uint32_t>& px) {
    double sa = 0, sb = 0;
    for (uint32_t i : px) {
        sa += a.pixels[i];
        sb += b.pixels[i];
    }
    return sa / sb;
}

// Standard error of a / b over the pixels, from the ratios of block x block tiles
// (tiles with fewer than a quarter of their pixels in the step are dropped): it counts the
// spatial structure inside the step (flat-field residue, correlated noise), not only photon noise.
double block_standard_error(const Image& a, const Image& b, const std::vector<uint32_t>& px,
                            int block) {
    const int w = a.width;
    struct Tile {
        double a = 0, b = 0;
        int n = 0;
    };
    std::map<std::pair<int, int>, Tile> tiles;
    for (uint32_t i : px) {
        Tile& t = tiles[{int(i % w) / block, int(i / w) / block}];
        t.a += a.pixels[i];
        t.b += b.pixels[i];
        t.n += 1;
    }
    std::vector<double> m; // each tile's ratio of sums, as the step's
    for (const auto& [k, t] : tiles)
        if (t.n * 4 >= block * block)
            m.push_back(t.a / t.b);
    if (m.size() < 2)
        return 0;
    double mean = 0, var = 0;
    for (double v : m)
        mean += v / double(m.size());
    for (double v : m)
        var += (v - mean) * (v - mean) / double(m.size() - 1);
    return std::sqrt(var / double(m.size()));
}

Image ratio_image(const Image& a, const Image& b) {
    Image r(a.width, a.height);
    for (size_t i = 0; i < a.size(); ++i)
        r.pixels[i] = b.pixels[i] > 0 ? a.pixels[i] / b.pixels[i] : NAN;
    return r;
}

} // namespace

void declare_stepwedge_model_options(Options& o) {
    declare_stepwedge_options(o);
    o.text("imaging.candidates", "scattered_background,beam_hardening,detector_offset,dose_drift",
           "candidate effects of the imaging model, comma-separated");
    o.text("imaging.noise_floor", "replicates",
           "noise floor of -ln T: scatter between the data sets (replicates) or the within-step "
           "standard error (pixels)",
           {"replicates", "pixels"});
}

StepWedgeModel::StepWedgeModel(const Options& o, const std::filesystem::path& data_root) {
    const StepWedgeExperiment e = load_stepwedge(o, data_root);
    for (const auto& s : e.sets)
        set_names_.push_back(s.name);
    for (const auto& n : split_list(o.get_text("imaging.candidates")))
        effects_.push_back(make_imaging_effect(n));
    noise_mode_ = o.get_text("imaging.noise_floor");

    // Steps, found once on the attenuation averaged over the data sets (the camera and wedges
    // did not move), so every set is measured on the same pixels.
    attenuation_ = Image(e.width, e.height, 0.f);
    for (const auto& s : e.sets)
        for (size_t i = 0; i < attenuation_.size(); ++i) {
            const double t = double(s.sample.pixels[i]) / s.empty.pixels[i];
            attenuation_.pixels[i] +=
                float((t > 0 && std::isfinite(t) ? -std::log(t) : 0.0) / double(e.sets.size()));
        }
    StepSearchSettings ss;
    ss.smoothing_sigma_px = o.get_real("imaging.smoothing_sigma");
    ss.flat_gradient_factor = o.get_real("imaging.flat_gradient_factor");
    ss.margin_px = int(o.get_integer("imaging.step_margin"));
    ss.min_area_px = int(o.get_integer("imaging.min_step_area"));
    ss.min_attenuation = o.get_real("imaging.min_attenuation");
    ss.level_tolerance = o.get_real("imaging.level_tolerance");
    search_ = find_steps(attenuation_, e.thickness_m, ss);

    const int block = int(o.get_integer("imaging.block"));
    const int dot_margin = int(o.get_integer("imaging.background_dot_margin"));
    facts_["sets"] = nlohmann::json::array();
    for (size_t si = 0; si < e.sets.size(); ++si) {
        const StepWedgeSet& s = e.sets[si];
        const auto dots_sample = sample_dots(s.bb_sample, e.bb_mask, dot_margin);
        const auto dots_empty = sample_dots(s.bb_empty, e.bb_mask, dot_margin);
        const Image bg_sample = background_field(dots_sample, e.width, e.height);
        const Image bg_empty = background_field(dots_empty, e.width, e.height);
        nlohmann::json sj{{"name", s.name},
                          {"open_level_counts", s.open_level},
                          {"dose_empty", s.dose_empty},
                          {"dose_sample", s.dose_sample},
                          {"dose_bb_empty", s.dose_bb_empty},
                          {"dose_bb_sample", s.dose_bb_sample},
                          {"spots_replaced", s.spots_replaced}};
        nlohmann::json dj = nlohmann::json::array();
        for (size_t k = 0; k < dots_sample.size(); ++k)
            dj.push_back({{"x_px", dots_sample[k].x},
                          {"y_px", dots_sample[k].y},
                          {"sample_over_open", dots_sample[k].value / s.open_level},
                          {"empty_over_open",
                           k < dots_empty.size() ? dots_empty[k].value / s.open_level : NAN}});
        sj["black_body_dots"] = dj;
        // Background over the open-beam region relative to the open beam (the images are dose
        // normalised, so the open beam level is the open-beam image there).
        const double open_bg_sample =
            masked_median(ratio_image(bg_sample, s.open_beam), e.open_region, "background");
        const double open_bg_empty =
            masked_median(ratio_image(bg_empty, s.open_beam), e.open_region, "background");
        sj["background_open_sample"] = open_bg_sample;
        sj["background_open_reference"] = open_bg_empty;
        if (!s.bb_open_beam.pixels.empty()) {
            // The instrument's own background (no wedge in the beam), for the report only.
            const auto dots_open = sample_dots(s.bb_open_beam, e.bb_mask, dot_margin);
            const Image bg_open = background_field(dots_open, e.width, e.height);
            sj["dose_bb_open_beam"] = s.dose_bb_open_beam;
            sj["background_open_open_beam"] = masked_median(
                ratio_image(bg_open, s.open_beam), e.open_region, "the open beam's background");
        }
        facts_["sets"].push_back(sj);
        for (const Plateau& p : search_.steps) {
            StepObservation st;
            st.background_sample_open = open_bg_sample;
            st.background_reference_open = open_bg_empty;
            st.set = int(si);
            st.thickness_m = p.thickness_m;
            st.background_sample = ratio_of_sums(bg_sample, s.empty, p.pixels);
            st.background_reference = ratio_of_sums(bg_empty, s.empty, p.pixels);
            double ref = 0;
            for (uint32_t i : p.pixels)
                ref += s.empty.pixels[i];
            st.reference_over_open = ref / double(p.pixels.size()) / s.open_level;
            steps_.push_back(st);
            const double T = ratio_of_sums(s.sample, s.empty, p.pixels);
            if (!(T > 0))
                throw InputError("step wedge: step of " + num(p.thickness_m * 1e3) + " mm in set " +
                                 s.name + " has a mean transmission " + num(T));
            obs_.labels.push_back(s.name + " l=" + num(p.thickness_m * 1e3, "%.2f") + "mm");
            obs_.values.push_back(-std::log(T));
            obs_.coordinate.push_back(p.thickness_m);
            obs_.group.push_back(s.name);
            pixel_sigma_.push_back(block_standard_error(s.sample, s.empty, p.pixels, block) / T);
        }
    }

    // Replicate noise floor: every step is measured once per data set; the pooled variance of
    // the sets' values about the step's mean over sets, N steps x (S - 1) degrees of freedom.
    const size_t S = e.sets.size(), N = search_.steps.size();
    double ss2 = 0;
    for (size_t i = 0; i < N; ++i) {
        double mean = 0;
        for (size_t s = 0; s < S; ++s)
            mean += obs_.values[s * N + i] / double(S);
        for (size_t s = 0; s < S; ++s)
            ss2 += std::pow(obs_.values[s * N + i] - mean, 2);
    }
    replicate_sigma_ = S > 1 ? std::sqrt(ss2 / double(N * (S - 1))) : 0.0;
    if (noise_mode_ == "replicates" && S < 2)
        throw InputError("imaging.noise_floor = replicates needs at least two data sets "
                         "(stepwedge.sets)");
    for (size_t i = 0; i < obs_.size(); ++i) {
        const double pix = pixel_sigma_[i];
        obs_.noise.push_back(noise_mode_ == "replicates" ? std::max(replicate_sigma_, pix) : pix);
        obs_.scale.push_back(obs_.values[i]);
    }
    obs_.unit = "1";
    obs_.coordinate_name = "water thickness";
    obs_.coordinate_unit = "m";
    obs_.error_metric = "RMS over all steps of all data sets of the relative residual of -ln T, "
                        "(measured - model) / measured";
    obs_.noise_source =
        noise_mode_ == "replicates"
            ? "replicate measurements: the " + std::to_string(S) +
                  " data sets measure every step; pooled standard deviation of -ln T about the "
                  "step's mean over the sets, " +
                  std::to_string(N * (S - 1)) +
                  " degrees of freedom: sigma = " + num(replicate_sigma_, "%.3g") +
                  " (never below the step's own block standard error)"
            : "within-step standard error of -ln T from the means of " + std::to_string(block) +
                  " x " + std::to_string(block) + " px blocks of the step";
    facts_["replicate_sigma"] = replicate_sigma_;
    facts_["gradient_threshold_per_px"] = search_.gradient_threshold;
    auto plateau_json = [&](const Plateau& p) {
        return nlohmann::json{
            {"thickness_m", p.thickness_m},       {"pixels", p.pixels.size()},
            {"x_center_px", p.x_center},          {"y_center_px", p.y_center},
            {"box_px", {p.x0, p.y0, p.x1, p.y1}}, {"attenuation_median", p.level}};
    };
    for (const auto& p : search_.steps)
        facts_["steps"].push_back(plateau_json(p));
    facts_["rejected_plateaus"] = nlohmann::json::array();
    for (const auto& p : search_.rejected)
        facts_["rejected_plateaus"].push_back(plateau_json(p));
}

std::vector<ParameterSpec> StepWedgeModel::base_parameters() const {
    std::vector<ParameterSpec> p;
    for (size_t s = 0; s < set_names_.size(); ++s) {
        // Start: the least-squares slope through the origin of this set's -ln T against l.
        double sxy = 0, sxx = 0;
        for (size_t i = 0; i < obs_.size(); ++i)
            if (steps_[i].set == int(s)) {
                sxy += obs_.values[i] * steps_[i].thickness_m;
                sxx += steps_[i].thickness_m * steps_[i].thickness_m;
            }
        p.push_back({"mu_" + set_names_[s], "1/m", sxy / sxx, 1.0,
                     "attenuation coefficient of the sample (Beer-Lambert)"});
    }
    return p;
}

std::vector<EffectSpec> StepWedgeModel::candidate_effects() const {
    std::vector<EffectSpec> e;
    for (const auto& f : effects_)
        e.push_back(f->spec(set_names_));
    return e;
}

std::vector<double> StepWedgeModel::predict(const Configuration& c) const {
    std::vector<double> y(steps_.size());
    for (size_t i = 0; i < steps_.size(); ++i) {
        const StepObservation& s = steps_[i];
        StepForward f;
        f.line_integral = c.base.at(s.set) * s.thickness_m;
        for (size_t k = 0; k < effects_.size(); ++k)
            effects_[k]->apply(s, c.effects.at(k), f);
        // A trial step of the fit may ask for a transmission <= 0; a huge -ln T makes the fit
        // reject it instead of failing.
        y[i] = -std::log(std::max(f.transmission(), 1e-12));
    }
    return y;
}

nlohmann::json StepWedgeModel::describe() const {
    return facts_;
}

std::string StepWedgeModel::report_section() const {
    std::ostringstream o;
    o << "## Step wedge\n\nSteps found (on -ln T averaged over the data sets, plateaus with "
         "gradient below "
      << num(search_.gradient_threshold, "%.3g") << " per px):\n\n"
      << "| thickness [mm] | pixels | centre x, y [px] | median -ln T |\n|---|---|---|---|\n";
    for (const auto& p : search_.steps)
        o << "| " << num(p.thickness_m * 1e3, "%.2f") << " | " << p.pixels.size() << " | "
          << num(p.x_center, "%.0f") << ", " << num(p.y_center, "%.0f") << " | "
          << num(p.level, "%.4f") << " |\n";
    for (const auto& p : search_.rejected)
        o << "| rejected | " << p.pixels.size() << " | " << num(p.x_center, "%.0f") << ", "
          << num(p.y_center, "%.0f") << " | " << num(p.level, "%.4f") << " |\n";
    o << "\nBackground behind the black-body dots over the open-beam region, as a fraction of the "
         "open beam (the open beam's own, from `bb_open_beam`, is the instrument's: it is not in "
         "the model, whose reference is the empty wedges):\n\n"
      << "| set | open beam | empty wedges | filled wedges |\n|---|---|---|---|\n";
    for (const auto& sj : facts_.at("sets"))
        o << "| " << sj.at("name").get<std::string>() << " | "
          << (sj.contains("background_open_open_beam")
                  ? num(sj.at("background_open_open_beam").get<double>(), "%.4f")
                  : std::string("not given"))
          << " | " << num(sj.at("background_open_reference").get<double>(), "%.4f") << " | "
          << num(sj.at("background_open_sample").get<double>(), "%.4f") << " |\n";
    o << "\nPer step and data set (background = black-body field / reference intensity):\n\n"
      << "| set | l [mm] | -ln T | -ln T / l [1/m] | background sample | background reference "
         "| block s.e. of -ln T |\n|---|---|---|---|---|---|---|\n";
    for (size_t i = 0; i < steps_.size(); ++i)
        o << "| " << set_names_[steps_[i].set] << " | " << num(steps_[i].thickness_m * 1e3, "%.2f")
          << " | " << num(obs_.values[i], "%.5f") << " | "
          << num(obs_.values[i] / steps_[i].thickness_m, "%.2f") << " | "
          << num(steps_[i].background_sample, "%.4f") << " | "
          << num(steps_[i].background_reference, "%.4f") << " | " << num(pixel_sigma_[i], "%.2g")
          << " |\n";
    return o.str();
}

void StepWedgeModel::write_artifacts(const std::filesystem::path& dir, const Configuration& base,
                                     const Configuration& final_fit) const {
    // -ln T / l against l: Beer-Lambert is a flat line; the data, the base and the final model.
    const auto yb = predict(base), yf = predict(final_fit);
    std::ostringstream d;
    d << "# thickness[m] measured_-lnT/l[1/m] base_model[1/m] final_model[1/m]\n";
    for (size_t s = 0; s < set_names_.size(); ++s) {
        d << "# set " << set_names_[s] << "\n";
        for (size_t i = 0; i < steps_.size(); ++i)
            if (steps_[i].set == int(s))
                d << num(steps_[i].thickness_m, "%.6g") << ' '
                  << num(obs_.values[i] / steps_[i].thickness_m, "%.6g") << ' '
                  << num(yb[i] / steps_[i].thickness_m, "%.6g") << ' '
                  << num(yf[i] / steps_[i].thickness_m, "%.6g") << '\n';
        d << "\n\n";
    }
    write_file_atomic(dir / "attenuation_per_thickness.dat", d.str());
    std::ostringstream gp;
    gp << gnuplot_preamble("attenuation_per_thickness")
       << "set xlabel 'water thickness [mm]'\nset ylabel '-ln(T) / l [1/m]'\nset key bottom left\n"
       << "plot ";
    for (size_t s = 0; s < set_names_.size(); ++s)
        gp << (s ? ", \\\n  " : "") << "'attenuation_per_thickness.dat' index " << s
           << " u ($1*1e3):2 w p pt 7 lc " << s + 1 << " t 'measured " << set_names_[s]
           << "', '' index " << s << " u ($1*1e3):3 w l dt 2 lc " << s + 1
           << " t 'base model', '' index " << s << " u ($1*1e3):4 w l lw 2 lc " << s + 1
           << " t 'final model'";
    gp << "\n";
    draw_plot(dir, "attenuation_per_thickness", gp.str());

    // Step map: -ln T (every 4th px) with the steps' pixels marked by their thickness.
    const int step = 4, w = attenuation_.width, h = attenuation_.height;
    std::vector<float> mark(attenuation_.size(), NAN);
    for (const auto& p : search_.steps)
        for (uint32_t i : p.pixels)
            mark[i] = float(p.thickness_m * 1e3);
    std::ostringstream m;
    m << "# x[px] y[px] -lnT step_thickness[mm] (nan: not a step)\n";
    for (int y = 0; y < h; y += step) {
        for (int x = 0; x < w; x += step) {
            const size_t i = size_t(y) * w + x;
            m << x << ' ' << y << ' ' << num(attenuation_.pixels[i], "%.4f") << ' '
              << (std::isnan(mark[i]) ? std::string("nan") : num(mark[i], "%.2f")) << '\n';
        }
        m << '\n';
    }
    write_file_atomic(dir / "step_map.dat", m.str());
    std::ostringstream g2;
    g2 << gnuplot_preamble("step_map", 1000, 650) << "set size ratio -1\nset xrange [0:" << w
       << "]\nset yrange [" << h
       << ":0]\nset xlabel 'x [px]'\nset ylabel 'y [px]'\n"
          "set multiplot layout 1,2\nset title '-ln T (mean over sets)'\nset cbrange [0:1.6]\n"
          "plot 'step_map.dat' u 1:2:3 w image notitle\nset title 'steps found [mm]'\n"
          "set cbrange [0:*]\nplot 'step_map.dat' u 1:2:4 w image notitle\nunset multiplot\n";
    draw_plot(dir, "step_map", g2.str());
}

} // namespace mush::diagnose::imaging

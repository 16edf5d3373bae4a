#include "experiment/radiograph_experiment.hpp"

#include "common/error.hpp"
#include "common/run_directory.hpp"
#include "common/text.hpp"
#include "dic/correlate.hpp"
#include "dic/sequence.hpp"
#include "dic/settings.hpp"
#include "experiment/drift_registration.hpp"
#include "normalize/normalize.hpp"
#include "xip/xip.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace mush::analysis {

namespace {

std::string mm(double m) {
    char b[32];
    std::snprintf(b, sizeof b, "%.2fmm", m * 1e3);
    return b;
}

// Mean of `value(k)` over the valid points of each of `bins` equal bins of `coord(k)` in
// [lo, hi); points outside or NaN are skipped. Bins with no point are NaN.
template <class Coord, class Value, class Keep>
std::vector<double> binned(size_t n, Coord coord, Value value, Keep keep, double lo, double hi,
                           int bins) {
    std::vector<double> sum(size_t(bins), 0.0);
    std::vector<int> count(size_t(bins), 0);
    for (size_t k = 0; k < n; ++k) {
        if (!keep(k))
            continue;
        const double c = coord(k), v = value(k);
        if (!std::isfinite(v) || c < lo || c >= hi)
            continue;
        const int b = std::min(bins - 1, int((c - lo) / (hi - lo) * bins));
        sum[size_t(b)] += v;
        count[size_t(b)] += 1;
    }
    for (int b = 0; b < bins; ++b)
        sum[size_t(b)] = count[size_t(b)] ? sum[size_t(b)] / count[size_t(b)] : NAN;
    return sum;
}

void add(ProfileSet& p, const std::string& group, const std::string& quantity,
         const std::vector<double>& values, double lo, double hi, const std::string& axis) {
    const int bins = int(values.size());
    for (int b = 0; b < bins; ++b) {
        const double c = lo + (b + 0.5) * (hi - lo) / bins;
        p.labels.push_back(group + " " + axis + "=" + mm(c));
        p.group.push_back(group);
        p.quantity.push_back(quantity);
        p.coordinate_m.push_back(c);
        p.value.push_back(values[size_t(b)]);
    }
}

} // namespace

void declare_experiment_options(Options& o, bool common) {
    if (common) {
        o.text("experiment.kind", "grain_liquid", "kind of experiment");
        o.text("experiment.description", "", "what the experiment is");
        o.real("experiment.pixel_size", 10e-6, "m", "detector pixel size", 0, 1, true);
        o.text("experiment.data", "", "unused by grain_liquid experiments");
    }
    o.text("experiment.alloy", "", "alloy (e.g. Al-15wt%Cu)");
    o.real("experiment.frame_interval", 1, "s", "time between radiographs", 0, 1e9, true);
    o.integer("experiment.window_only_rows", 0, "px",
              "top rows that see only the cell windows (dose reference region)", 0);
    o.text("experiment.stack", "radiographs.tif", "raw radiographs, one page per frame (16-bit)");
    o.text("experiment.dark", "dark.tif", "dark image (no beam)");
    o.text("experiment.open_beam", "open_beam.tif", "open-beam image (beam, no sample)");
    o.real("sample.width", 0, "m", "sample width", 0);
    o.real("sample.height", 0, "m", "sample height", 0);
    o.real("sample.thickness", 180e-6, "m", "sample (alloy) thickness", 0, 1, true);
    o.real("sample.mean_grain_size", 130e-6, "m", "mean equivalent grain diameter d", 0, 1, true);
    o.real("sample.solid_fraction", 0.66, "1", "solid fraction", 0, 1);
    o.real("sample.mu_liquid", 4910, "1/m", "X-ray absorption of the liquid mu_L", 0);
    o.real("sample.mu_solid", 2130, "1/m", "X-ray absorption of the solid mu_S", 0);
    o.real("plate.x_min", 0, "m", "push plate's left end, from the field of view's left edge");
    o.real("plate.x_max", 0, "m", "push plate's right end, from the field of view's left edge");
    o.real("plate.y", 0, "m", "plate's top face at frame 0, above the field of view's bottom");
    o.real("plate.speed", 30e-6, "m/s", "push-plate speed", 0, 1, true);
    o.text("fiducials.x", "",
           "fiducial markers' centres in frame 0 (m, comma-separated), from the field of view's "
           "left edge; empty: no markers, no registration");
    o.text("fiducials.y", "",
           "the same markers' centres in frame 0 (m, comma-separated), up from the field of "
           "view's bottom edge; they must lie in the window-only rows");
    o.real("fiducials.radius", 40e-6, "m", "fiducial markers' radius", 0, 1, true);
}

namespace {
std::vector<double> metres(const Options& o, const std::string& key) {
    std::vector<double> v;
    for (const auto& t : split_list(o.get_text(key))) {
        size_t used = 0;
        double x = NAN;
        try {
            x = std::stod(t, &used);
        } catch (const std::exception&) {
            used = 0;
        }
        if (used != t.size() || !std::isfinite(x))
            throw InputError(key + ": '" + t + "' in '" + o.get_text(key) +
                             "' is not a number (expected positions in m, comma-separated)");
        v.push_back(x);
    }
    return v;
}
} // namespace

ExperimentDeclaration experiment_declaration(const Options& o) {
    ExperimentDeclaration d;
    d.alloy = o.get_text("experiment.alloy");
    d.pixel_size_m = o.get_real("experiment.pixel_size");
    d.window_only_rows = int(o.get_integer("experiment.window_only_rows"));
    d.frame_interval_s = o.get_real("experiment.frame_interval");
    d.mu_liquid_per_m = o.get_real("sample.mu_liquid");
    d.mu_solid_per_m = o.get_real("sample.mu_solid");
    d.mean_grain_size_m = o.get_real("sample.mean_grain_size");
    d.solid_fraction = o.get_real("sample.solid_fraction");
    d.sample_width_m = o.get_real("sample.width");
    d.sample_height_m = o.get_real("sample.height");
    d.sample_thickness_m = o.get_real("sample.thickness");
    d.plate_x_min_m = o.get_real("plate.x_min");
    d.plate_x_max_m = o.get_real("plate.x_max");
    d.plate_y_m = o.get_real("plate.y");
    d.plate_speed_m_per_s = o.get_real("plate.speed");
    d.fiducials.x_m = metres(o, "fiducials.x");
    d.fiducials.y_m = metres(o, "fiducials.y");
    d.fiducials.radius_m = o.get_real("fiducials.radius");
    if (d.fiducials.x_m.size() != d.fiducials.y_m.size())
        throw InputError("fiducials.x and fiducials.y: " + std::to_string(d.fiducials.x_m.size()) +
                         " and " + std::to_string(d.fiducials.y_m.size()) +
                         " positions; expected one y for each x");
    if (!(d.plate_x_max_m > d.plate_x_min_m))
        throw InputError("experiment: plate.x_max must exceed plate.x_min");
    return d;
}

ExperimentAnalysis analyse_experiment(const ImageStack& raw, const Image& dark,
                                      const Image& open_beam, const ExperimentDeclaration& d,
                                      int bins) {
    const double t0 = wall_seconds();
    if (raw.size() < 2)
        throw InputError("experiment: the radiograph stack needs at least two frames, it has " +
                         std::to_string(raw.size()));
    const int W = raw.width(), H = raw.height();
    if (!dark.same_shape(raw.frames[0]) || !open_beam.same_shape(raw.frames[0]))
        throw InputError("experiment: dark and open-beam images must be " + std::to_string(W) +
                         " x " + std::to_string(H) + " px like the radiographs");
    const double p = d.pixel_size_m;
    const double d_px = d.mean_grain_size_m / p;
    const double plate_x_px = 0.5 * (d.plate_x_min_m + d.plate_x_max_m) / p - 0.5;
    const double plate_row = H - 0.5 - d.plate_y_m / p;
    if (plate_x_px < 0 || plate_x_px >= W || plate_row < d.window_only_rows || plate_row > H)
        throw InputError("experiment: the push plate (x " + mm(d.plate_x_min_m) + " to " +
                         mm(d.plate_x_max_m) + ", y " + mm(d.plate_y_m) +
                         ") is outside the field of view");

    ExperimentAnalysis a;
    // Normalisation: dark, open beam, and every frame's dose scaled to frame 0's in the
    // window-only rows (a decaying or drifting beam current cancels there). With fiducials the
    // dose comes after the registration: in registered frames the window-only rows are the
    // cell's, which a drifting sample's edge does not enter.
    const bool registering = !d.fiducials.empty();
    NormalizationSettings ns;
    if (d.window_only_rows > 0 && !registering)
        ns.dose_region = Region{0, 0, W, d.window_only_rows};
    ImageStack T;
    T.pixel_size_m = p;
    for (size_t k = 0; k < raw.size(); ++k) {
        if (!raw.frames[k].same_shape(raw.frames[0]))
            throw InputError("experiment: frame " + std::to_string(k) + " differs in size");
        NormalizationReport rep;
        T.push(normalize_intensity(raw.frames[k], dark, open_beam, ns, &rep), raw.info[k]);
        if (k == 0)
            ns.dose_reference = rep.dose_region_mean;
    }
    // Rows at the top that the analysis leaves out: the window-only rows, and with an upward
    // drift as many more as it moved (a sample edge fixed to the detector rather than the cell
    // would show there after the registration).
    int excluded_rows = d.window_only_rows;
    if (registering) {
        if (d.window_only_rows <= 0)
            throw InputError("fiducials: markers are declared but experiment.window_only_rows is " +
                             std::to_string(d.window_only_rows) +
                             "; they must lie in window-only rows at the top (> 0)");
        // Each marker, with its blur, must lie in the window-only rows, where nothing but the
        // windows lies behind it, 3 rows clear of the sample's blurred edge, and its tracking
        // window across x inside the image (drift_registration.hpp).
        const double r_px = d.fiducials.radius_m / p;
        const double reach_y = r_px + 2, half_x = std::ceil(r_px) + 5;
        std::vector<double> mx, my;
        for (size_t i = 0; i < d.fiducials.x_m.size(); ++i) {
            mx.push_back(d.fiducials.x_m[i] / p - 0.5);
            my.push_back(H - 0.5 - d.fiducials.y_m[i] / p);
            const std::string which =
                "fiducials: entry " + std::to_string(i + 1) + " of fiducials.x / fiducials.y (x " +
                mm(d.fiducials.x_m[i]) + ", y " + mm(d.fiducials.y_m[i]) + ": column " +
                std::to_string(mx.back()) + ", row " + std::to_string(my.back()) + ")";
            if (my.back() - reach_y < 0 || my.back() + reach_y > d.window_only_rows - 4)
                throw InputError(which + ": the marker's radius + 2 px must lie within rows 0 to " +
                                 std::to_string(d.window_only_rows - 4) +
                                 " (the window-only rows, 3 short of the sample)");
            if (mx.back() - half_x < 0 || mx.back() + half_x > W - 1)
                throw InputError(
                    which + ": its tracking window of " + std::to_string(int(2 * half_x + 1)) +
                    " px across leaves the image (columns 0 to " + std::to_string(W - 1) + ")");
        }
        const MarkerDrift md = track_markers(T, mx, my, r_px, d.window_only_rows);
        const Region dose{0, 0, W, d.window_only_rows};
        double reference = NAN, up_px = 0;
        for (size_t k = 0; k < T.size(); ++k) {
            if (k > 0)
                T.frames[k] = shifted_back(T.frames[k], md.dx_px[k], md.dy_px[k]);
            const double mean = region_mean(T.frames[k], dose);
            if (k == 0)
                reference = mean;
            const float scale = static_cast<float>(reference / mean);
            for (float& v : T.frames[k].pixels)
                v *= scale;
            up_px = std::max(up_px, -md.dy_px[k]);
            a.drift_x_m.push_back(md.dx_px[k] * p);
            a.drift_y_m.push_back(-md.dy_px[k] * p); // image rows run down
            a.drift_spread_m.push_back(md.spread_px[k] * p);
        }
        excluded_rows += int(std::ceil(up_px));
    }
    for (size_t k = 0; k < raw.size(); ++k)
        a.plate_displacement_m.push_back(d.plate_speed_m_per_s * d.frame_interval_s * double(k));

    // XIP (Eqs. 2-9).
    XipSettings xs;
    xs.grain_size_px = d_px;
    xs.mu_liquid_per_m = d.mu_liquid_per_m;
    xs.mu_solid_per_m = d.mu_solid_per_m;
    xs.pixel_size_m = p;
    xs.exclude_top_rows = excluded_rows;
    const XipReference ref = xip_reference(T.frames[0], xs);
    a.g_S0 = ref.g_S;
    a.L_alloy0_m = ref.L_alloy;
    a.rev_px = xs.rev();
    for (size_t k = 1; k < T.size(); ++k)
        a.eps_vol.push_back(xip_frame(ref, T.frames[k], xs).eps_vol);

    // DIC of the sequence (sum of frame-to-frame increments).
    DicSettings ds;
    ds.subset = paper_subset_px(d_px);
    ds.step = std::max(2, paper_step_px(d_px));
    // A frame-to-frame increment is a fraction of a grain: a search of 0.6 d finds it and keeps
    // the points nearer the image edge than subset/2 + 16 px (the default radius) usable.
    ds.search_radius = std::max(4, int(std::ceil(0.6 * d_px)));
    a.subset_px = ds.subset;
    a.step_px = ds.step;
    std::vector<double> valid;
    a.dic = accumulate_sequence(T, ds, &valid);
    a.dic_valid_fraction = valid.empty() ? 0 : valid.back();

    // Profiles of the last frame.
    const DicField& f = a.dic.back();
    const double up = a.plate_displacement_m.back();
    const double top_row = excluded_rows + 0.5 * ds.subset;      // highest usable DIC row
    const double height_above_m = (plate_row - top_row) * p;     // H above the plate
    if (!(height_above_m > 2 * d.mean_grain_size_m))
        throw InputError("experiment: less than two grains of field of view above the plate");
    ProfileLine line;
    line.x_px = plate_x_px;
    line.y_plate_px = plate_row;
    line.pixel_size_m = p;
    line.y1_m = d.mean_grain_size_m;
    line.y2_m = height_above_m;
    line.dy_m = 1e-6;
    a.delta_last = displacement_profile(f, line, up);
    const auto rel = a.delta_last.relative();
    ProfileSet& ps = a.profiles;
    add(ps, "delta_ahead", "displacement / u_p",
        binned(
            rel.size(), [&](size_t k) { return a.delta_last.Y_m[k]; },
            [&](size_t k) { return rel[k]; }, [](size_t) { return true; }, line.y1_m, line.y2_m,
            bins),
        line.y1_m, line.y2_m, "Y");
    // Grid point k: x in m from the left edge, height above the plate in m.
    auto gx = [&](size_t k) { return (f.x(int(k % size_t(f.nx))) + 0.5) * p; };
    auto above = [&](size_t k) { return (plate_row - f.y(int(k / size_t(f.nx)))) * p; };
    auto uy = [&](size_t k) { return -f.v[k] * p / up; }; // image rows run down
    auto ux = [&](size_t k) { return f.u[k] * p / up; };
    // Across x: the span of the DIC grid (the subsets fit there), not the whole detector.
    const double xa = f.x(0) * p, xb = (f.x(f.nx - 1) + 1) * p, Hm = height_above_m;
    auto band = [&](double lo, double hi) {
        return [&, lo, hi](size_t k) { return f.valid(k) && above(k) >= lo && above(k) < hi; };
    };
    add(ps, "uy_near", "displacement / u_p",
        binned(f.size(), gx, uy, band(0, Hm / 3), xa, xb, bins), xa, xb, "x");
    add(ps, "uy_far", "displacement / u_p",
        binned(f.size(), gx, uy, band(2 * Hm / 3, Hm), xa, xb, bins), xa, xb, "x");
    add(ps, "ux_mid", "displacement / u_p", binned(f.size(), gx, ux, band(0, Hm), xa, xb, bins), xa,
        xb, "x");
    // eps_vol above the plate, averaged over the plate's width, along y. XIP's field is of the
    // last frame as it is (not of the reference like DIC's): Y is measured from where the plate
    // is then. From its frame-0 place, the rows it has swept (5 d of travel: the first 650 um)
    // read g_S0 / g_S of the plate itself (the plate is not the pack: up to 37 there).
    const double plate_row_last = plate_row - up / p;
    const double eps_y2_m = height_above_m - up;
    if (!(eps_y2_m > 2 * d.mean_grain_size_m))
        throw InputError("experiment: less than two grains of field of view above the plate's "
                         "last position (the plate travels " +
                         mm(up) + ")");
    const Image& e = a.eps_vol.back();
    const int x0 = std::max(0, int(std::floor(d.plate_x_min_m / p)));
    const int x1 = std::min(W, int(std::ceil(d.plate_x_max_m / p)));
    const size_t n = size_t(W) * size_t(H);
    add(ps, "eps_vol", "volumetric strain",
        binned(
            n, [&](size_t k) { return (plate_row_last - double(k / size_t(W))) * p; },
            [&](size_t k) { return double(e.pixels[k]); },
            [&](size_t k) {
                const int x = int(k % size_t(W));
                return x >= x0 && x < x1;
            },
            line.y1_m, eps_y2_m, bins),
        line.y1_m, eps_y2_m, "Y");
    a.wall_s = wall_seconds() - t0;
    return a;
}

} // namespace mush::analysis

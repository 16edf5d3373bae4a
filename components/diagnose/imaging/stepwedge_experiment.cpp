#include "imaging/stepwedge_experiment.hpp"

#include "common/error.hpp"
#include "common/text.hpp"
#include "image/filters.hpp"
#include "normalize/normalize.hpp"
#include "tiff/tiff_io.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace mush::diagnose::imaging {

using analysis::Image;

void declare_stepwedge_options(Options& o) {
    o.text("stepwedge.thicknesses", "",
           "step thicknesses along the beam [m], comma-separated, in increasing order");
    o.text("stepwedge.sets", "", "names of the data sets (exposures), comma-separated");
    o.text("stepwedge.dark", "", "dark-current image of a set ({set} is replaced by its name)");
    o.text("stepwedge.open_beam", "", "open-beam image of a set");
    o.text("stepwedge.empty", "", "image of the empty wedges");
    o.text("stepwedge.sample", "", "image of the filled wedges");
    o.text("stepwedge.bb_open_beam", "", "open beam with the black-body grid (optional)");
    o.text("stepwedge.bb_empty", "", "empty wedges with the black-body grid");
    o.text("stepwedge.bb_sample", "", "filled wedges with the black-body grid");
    o.text("stepwedge.bb_mask", "", "image, non-zero on the black-body dots");
    o.real("imaging.outlier_threshold", 5, "1",
           "gamma spots: pixels this many robust sigmas from their 3x3 median are replaced", 0);
    o.real("imaging.open_tolerance", 0.03, "1",
           "open-beam region: empty/open and sample/open within this fraction of their medians", 0,
           1, true);
    o.integer("imaging.dot_exclusion", 25, "px",
              "pixels this close to a black-body dot are not open beam", 0, 1000);
    o.real("imaging.smoothing_sigma", 2, "px", "Gaussian smoothing before the step search", 0);
    o.real("imaging.flat_gradient_factor", 4, "1",
           "a pixel is on a plateau when its gradient is below this x the image's median gradient",
           0, 1e6, true);
    o.integer("imaging.step_margin", 8, "px", "pixels kept this far inside a plateau's edge", 0,
              1000);
    o.integer("imaging.min_step_area", 3000, "px", "smallest plateau that can be a step", 1);
    o.real("imaging.min_attenuation", 0.02, "1", "plateaus with -ln T below this are not steps", 0);
    o.real("imaging.level_tolerance", 0.1, "1",
           "pixels of one step stay this close to its mean -ln T (smoothed)", 0, 10, true);
    o.integer("imaging.block", 16, "px",
              "side of the blocks whose means give the within-step standard error", 2, 1000);
    o.integer("imaging.background_dot_margin", 3, "px",
              "pixels this far inside a black-body dot's mask are averaged", 0, 100);
}

double masked_median(const Image& im, const std::vector<uint8_t>& mask, const std::string& what) {
    std::vector<float> v;
    for (size_t i = 0; i < im.size(); ++i)
        if (mask[i] && std::isfinite(im.pixels[i]))
            v.push_back(im.pixels[i]);
    if (v.empty())
        throw InputError("step wedge: no pixel to measure " + what + " on");
    std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
    return v[v.size() / 2];
}

namespace {

std::string required(const Options& o, const std::string& key) {
    const std::string& v = o.get_text(key);
    if (v.empty())
        throw InputError("experiment: key '" + key + "' is required for kind stepwedge (" +
                         o.source(key) + ")");
    return v;
}

std::filesystem::path file_of(const Options& o, const std::string& key, const std::string& set,
                              const std::filesystem::path& dir) {
    std::string name = required(o, key);
    for (size_t p; (p = name.find("{set}")) != std::string::npos;)
        name.replace(p, 5, set);
    const auto path = dir / name;
    if (!std::filesystem::exists(path))
        throw InputError("experiment: " + key + " = '" + name + "' for set '" + set + "': file '" +
                         path.string() + "' not found");
    return path;
}

Image read_clean(const std::filesystem::path& p, double threshold, size_t* spots) {
    Image im = analysis::read_tiff_image(p);
    *spots += analysis::replace_outliers(im, threshold);
    return im;
}

void subtract(Image& a, const Image& dark, const std::filesystem::path& p) {
    if (!a.same_shape(dark))
        throw InputError("step wedge: image '" + p.string() + "' is " + std::to_string(a.width) +
                         "x" + std::to_string(a.height) + " px, its dark current " +
                         std::to_string(dark.width) + "x" + std::to_string(dark.height));
    for (size_t i = 0; i < a.size(); ++i)
        a.pixels[i] -= dark.pixels[i];
}

Image ratio(const Image& a, const Image& b) {
    Image r(a.width, a.height);
    for (size_t i = 0; i < a.size(); ++i)
        r.pixels[i] = b.pixels[i] > 0 ? a.pixels[i] / b.pixels[i] : NAN;
    return r;
}

void scale(Image& a, double f) {
    for (float& v : a.pixels)
        v = float(v / f);
}

} // namespace

StepWedgeExperiment load_stepwedge(const Options& o, const std::filesystem::path& data_root) {
    StepWedgeExperiment e;
    e.data_dir = data_root / required(o, "experiment.data");
    if (!std::filesystem::is_directory(e.data_dir))
        throw InputError("experiment: data = '" + o.get_text("experiment.data") + "': folder '" +
                         e.data_dir.string() + "' not found");
    e.pixel_size_m = o.get_real("experiment.pixel_size");
    for (const auto& t : split_list(required(o, "stepwedge.thicknesses"))) {
        try {
            e.thickness_m.push_back(std::stod(t));
        } catch (...) {
            throw InputError("experiment: stepwedge.thicknesses: '" + t + "' is not a number");
        }
        if (!(e.thickness_m.back() > 0) || e.thickness_m.back() > 1)
            throw InputError("experiment: stepwedge.thicknesses: " + t +
                             " m is outside (0, 1] m (thicknesses are in metres)");
    }
    if (e.thickness_m.size() < 3 || !std::is_sorted(e.thickness_m.begin(), e.thickness_m.end()))
        throw InputError("experiment: stepwedge.thicknesses needs at least 3 values in "
                         "increasing order");
    const auto set_names = split_list(required(o, "stepwedge.sets"));
    const double thr = o.get_real("imaging.outlier_threshold");
    const double tol = o.get_real("imaging.open_tolerance");

    const Image mask_im = analysis::read_tiff_image(e.data_dir / required(o, "stepwedge.bb_mask"));
    e.width = mask_im.width;
    e.height = mask_im.height;
    e.bb_mask.resize(mask_im.size());
    for (size_t i = 0; i < mask_im.size(); ++i)
        e.bb_mask[i] = mask_im.pixels[i] > 0;
    // Pixels near a dot: square dilation of the mask by dot_exclusion.
    std::vector<uint8_t> near_dot(mask_im.size(), 0);
    {
        Image m(e.width, e.height);
        for (size_t i = 0; i < m.size(); ++i)
            m.pixels[i] = e.bb_mask[i];
        const Image d = analysis::box_mean(m, int(o.get_integer("imaging.dot_exclusion")));
        for (size_t i = 0; i < d.size(); ++i)
            near_dot[i] = d.pixels[i] > 0;
    }

    for (const auto& name : set_names) {
        StepWedgeSet s;
        s.name = name;
        size_t spots = 0;
        const auto p_dark = file_of(o, "stepwedge.dark", name, e.data_dir);
        Image dark = read_clean(p_dark, thr, &spots);
        auto load = [&](const std::string& key) {
            const auto p = file_of(o, key, name, e.data_dir);
            Image im = read_clean(p, thr, &spots);
            subtract(im, dark, p);
            if (!im.same_shape(mask_im))
                throw InputError("step wedge: '" + p.string() + "' and the black-body mask " +
                                 "differ in size");
            return im;
        };
        s.open_beam = load("stepwedge.open_beam");
        s.empty = load("stepwedge.empty");
        s.sample = load("stepwedge.sample");
        s.bb_empty = load("stepwedge.bb_empty");
        s.bb_sample = load("stepwedge.bb_sample");
        if (!o.get_text("stepwedge.bb_open_beam").empty())
            s.bb_open_beam = load("stepwedge.bb_open_beam");
        s.spots_replaced = spots;

        // Open-beam region, found from the first set: where neither the wedges nor their frames
        // change the open beam (ratios near their medians, which the open area dominates).
        const Image rE = analysis::box_mean(ratio(s.empty, s.open_beam), 2);
        const Image rH = analysis::box_mean(ratio(s.sample, s.open_beam), 2);
        if (e.open_region.empty()) {
            std::vector<uint8_t> all(rE.size(), 1);
            const double mE = masked_median(rE, all, "the empty/open-beam ratio");
            const double mH = masked_median(rH, all, "the sample/open-beam ratio");
            e.open_region.assign(rE.size(), 0);
            size_t n = 0;
            for (size_t i = 0; i < rE.size(); ++i) {
                e.open_region[i] = !near_dot[i] && std::fabs(rE.pixels[i] / mE - 1) < tol &&
                                   std::fabs(rH.pixels[i] / mH - 1) < tol;
                n += e.open_region[i];
            }
            if (n < 1000)
                throw InputError("step wedge: only " + std::to_string(n) +
                                 " open-beam pixels found (imaging.open_tolerance = " +
                                 std::to_string(tol) + ")");
        }
        // Dose of each image relative to the open beam, measured in the open region.
        s.dose_empty = masked_median(rE, e.open_region, "the dose of the empty image");
        s.dose_sample = masked_median(rH, e.open_region, "the dose of the sample image");
        s.dose_bb_empty = masked_median(analysis::box_mean(ratio(s.bb_empty, s.open_beam), 2),
                                        e.open_region, "the dose of the black-body empty image");
        s.dose_bb_sample = masked_median(analysis::box_mean(ratio(s.bb_sample, s.open_beam), 2),
                                         e.open_region, "the dose of the black-body sample image");
        if (!s.bb_open_beam.pixels.empty()) {
            s.dose_bb_open_beam =
                masked_median(analysis::box_mean(ratio(s.bb_open_beam, s.open_beam), 2),
                              e.open_region, "the dose of the black-body open-beam image");
            scale(s.bb_open_beam, s.dose_bb_open_beam);
        }
        s.open_level = masked_median(s.open_beam, e.open_region, "the open-beam level");
        scale(s.empty, s.dose_empty);
        scale(s.sample, s.dose_sample);
        scale(s.bb_empty, s.dose_bb_empty);
        scale(s.bb_sample, s.dose_bb_sample);
        e.sets.push_back(std::move(s));
    }
    if (e.sets.empty())
        throw InputError("experiment: stepwedge.sets names no data set");
    return e;
}

} // namespace mush::diagnose::imaging

#include "normalize/normalize.hpp"

#include "common/error.hpp"
#include "image/filters.hpp"

#include <algorithm>
#include <cmath>

namespace mush::analysis {

size_t replace_outliers(Image& im, double threshold) {
    if (threshold <= 0)
        return 0;
    const Image med = median3x3(im);
    std::vector<float> res(im.size());
    for (size_t k = 0; k < im.size(); ++k)
        res[k] = std::fabs(im.pixels[k] - med.pixels[k]);
    std::vector<float> tmp = res;
    std::nth_element(tmp.begin(), tmp.begin() + tmp.size() / 2, tmp.end());
    const double sigma = 1.4826 * tmp[tmp.size() / 2];
    if (!(sigma > 0))
        return 0;
    size_t n = 0;
    for (size_t k = 0; k < im.size(); ++k)
        if (res[k] > threshold * sigma) {
            im.pixels[k] = med.pixels[k];
            ++n;
        }
    return n;
}

double region_mean(const Image& im, const Region& r) {
    if (r.empty() || r.x0 < 0 || r.y0 < 0 || r.x0 + r.width > im.width ||
        r.y0 + r.height > im.height)
        throw InputError("dose region " + std::to_string(r.width) + "x" +
                         std::to_string(r.height) + "+" + std::to_string(r.x0) + "+" +
                         std::to_string(r.y0) + " px is not inside the " +
                         std::to_string(im.width) + "x" + std::to_string(im.height) + " px image");
    double s = 0;
    for (int j = r.y0; j < r.y0 + r.height; ++j)
        for (int i = r.x0; i < r.x0 + r.width; ++i)
            s += im.at(i, j);
    return s / (double(r.width) * r.height);
}

Image normalize_intensity(const Image& raw, const Image& dark, const Image& open,
                          const NormalizationSettings& s, NormalizationReport* rep) {
    if (!raw.same_shape(dark) || !raw.same_shape(open))
        throw InputError("normalisation: image " + std::to_string(raw.width) + "x" +
                         std::to_string(raw.height) + " px, dark " + std::to_string(dark.width) +
                         "x" + std::to_string(dark.height) + " px and open beam " +
                         std::to_string(open.width) + "x" + std::to_string(open.height) +
                         " px must have the same size");
    NormalizationReport r;
    // All three cleaned: a hot pixel of the dark current is in every image, and cleaned in the
    // raw and open-beam images only it gave (r - h) / (o - h) there (NaN for h > o).
    Image a = raw, o = open, d = dark;
    r.outliers = replace_outliers(a, s.outlier_threshold);
    replace_outliers(o, s.outlier_threshold);
    replace_outliers(d, s.outlier_threshold);
    Image t(raw.width, raw.height);
    for (size_t k = 0; k < t.size(); ++k) {
        const double den = double(o.pixels[k]) - d.pixels[k];
        t.pixels[k] = den > 0 ? static_cast<float>((a.pixels[k] - d.pixels[k]) / den)
                              : std::numeric_limits<float>::quiet_NaN();
    }
    if (!s.dose_region.empty()) {
        r.dose_region_mean = region_mean(t, s.dose_region);
        if (std::isfinite(s.dose_reference) && r.dose_region_mean > 0) {
            r.dose_factor = r.dose_region_mean / s.dose_reference;
            for (float& v : t.pixels)
                v = static_cast<float>(v / r.dose_factor);
        }
    }
    if (rep)
        *rep = r;
    return t;
}

} // namespace mush::analysis

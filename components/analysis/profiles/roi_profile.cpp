#include "profiles/roi_profile.hpp"

#include "common/error.hpp"

#include <cmath>

namespace mush::analysis {

namespace {
void check_roi(const Region& r, int w, int h) {
    if (r.empty() || r.x0 < 0 || r.y0 < 0 || r.x0 + r.width > w || r.y0 + r.height > h)
        throw InputError("ROI " + std::to_string(r.width) + "x" + std::to_string(r.height) + "+" +
                         std::to_string(r.x0) + "+" + std::to_string(r.y0) +
                         " px is not inside the " + std::to_string(w) + "x" + std::to_string(h) +
                         " px field");
}
void finish(RoiProfile& p, const std::vector<double>& sum) {
    p.mean.resize(sum.size());
    for (size_t i = 0; i < sum.size(); ++i)
        p.mean[i] = p.count[i] ? sum[i] / p.count[i] : NAN;
}
} // namespace

RoiProfile roi_profile(const Image& im, const Region& r, AverageAlong along) {
    check_roi(r, im.width, im.height);
    RoiProfile p;
    const int n = along == AverageAlong::Y ? r.width : r.height;
    std::vector<double> sum(n, 0.0);
    p.count.assign(n, 0);
    for (int k = 0; k < n; ++k)
        p.coordinate_px.push_back(along == AverageAlong::Y ? r.x0 + k : r.y0 + k);
    for (int j = r.y0; j < r.y0 + r.height; ++j)
        for (int i = r.x0; i < r.x0 + r.width; ++i) {
            const float v = im.at(i, j);
            if (!std::isfinite(v))
                continue;
            const int k = along == AverageAlong::Y ? i - r.x0 : j - r.y0;
            sum[k] += v;
            ++p.count[k];
        }
    finish(p, sum);
    return p;
}

RoiProfile roi_profile(const DicField& f, const std::vector<double>& values, const Region& r,
                       AverageAlong along) {
    RoiProfile p;
    const int n = along == AverageAlong::Y ? f.nx : f.ny;
    std::vector<double> sum(n, 0.0);
    p.count.assign(n, 0);
    for (int j = 0; j < f.ny; ++j)
        for (int i = 0; i < f.nx; ++i) {
            const int x = f.x(i), y = f.y(j);
            if (x < r.x0 || y < r.y0 || x >= r.x0 + r.width || y >= r.y0 + r.height)
                continue;
            const double v = values[f.index(i, j)];
            if (!std::isfinite(v))
                continue;
            const int k = along == AverageAlong::Y ? i : j;
            sum[k] += v;
            ++p.count[k];
        }
    std::vector<double> s2;
    RoiProfile q;
    for (int k = 0; k < n; ++k)
        if (p.count[k]) {
            q.coordinate_px.push_back(along == AverageAlong::Y ? f.x(k) : f.y(k));
            q.count.push_back(p.count[k]);
            s2.push_back(sum[k]);
        }
    if (q.count.empty())
        throw InputError("ROI " + std::to_string(r.width) + "x" + std::to_string(r.height) + "+" +
                         std::to_string(r.x0) + "+" + std::to_string(r.y0) +
                         " px holds no valid DIC point");
    finish(q, s2);
    return q;
}

std::vector<double> dic_divergence(const DicField& f) {
    std::vector<double> d(f.size());
    for (size_t k = 0; k < f.size(); ++k)
        d[k] = f.exx[k] + f.eyy[k];
    return d;
}

} // namespace mush::analysis

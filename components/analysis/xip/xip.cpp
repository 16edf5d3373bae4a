#include "xip/xip.hpp"

#include "common/error.hpp"
#include "image/filters.hpp"
#include "xip/rolling_ball.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace mush::analysis {
namespace {

constexpr float nanf_ = std::numeric_limits<float>::quiet_NaN();

Image scaled(const Image& in, double k) {
    Image o = in;
    for (float& v : o.pixels)
        v = static_cast<float>(v * k);
    return o;
}

void rolling_pair(const Image& I, const XipSettings& s, double scale, Image& mn, Image& mx) {
    RollingBallOptions o;
    o.radius_px = s.ball_radius();
    o.presmooth = s.presmooth && s.ball_presmooth_sigma_px <= 0;
    const Image b = scaled(s.ball_presmooth_sigma_px > 0 ? gaussian_blur(I, s.ball_presmooth_sigma_px) : I,
                           scale);
    mn = scaled(rolling_ball_min(b, o), 1 / scale);
    mx = scaled(rolling_ball_max(b, o), 1 / scale);
}

void check_input(const Image& I, const char* what) {
    if (I.empty())
        throw InputError(std::string("XIP: the ") + what + " image is empty");
    for (float v : I.pixels)
        if (!(v > 0) || !std::isfinite(v))
            throw InputError(std::string("XIP: the ") + what +
                             " image has non-positive or non-finite intensities; give "
                             "transmitted intensity (dark-subtracted counts or normalised)");
}

} // namespace

// Robust pixel noise of a ratio image: 1.4826 MAD of its residual to the 3x3 median over 0.869.
// The residual is narrower than the noise, not wider (the pixel is one of its own median's
// nine): on white Gaussian noise 1.4826 MAD of it is 0.869 sigma. Until session 29 it was
// divided by 1.13 as if wider, which read 0.77 sigma and made the "3 sigma" range tolerance
// 2.3 sigma where it exceeds the 0.05 floor (a review; `test_analysis_synth_xip`).
double ratio_noise(const Image& ratio, int exclude_top_rows) {
    Image clean = ratio;
    for (float& v : clean.pixels)
        if (!std::isfinite(v))
            v = 0;
    const Image med = median3x3(clean);
    std::vector<float> res;
    res.reserve(ratio.size());
    for (int j = exclude_top_rows; j < ratio.height; ++j)
        for (int i = 0; i < ratio.width; ++i)
            res.push_back(std::fabs(clean.at(i, j) - med.at(i, j)));
    if (res.empty())
        return 0;
    std::nth_element(res.begin(), res.begin() + res.size() / 2, res.end());
    return 1.4826 * res[res.size() / 2] / 0.869;
}

namespace {

// Noise tolerance of the [0, 1] test; never below 0.05 so that noise-free images (and the
// percent-level thickness error of frame n) do not flag whole phases.
double range_tolerance(const XipSettings& s, double noise) {
    return s.range_tolerance_sigmas > 0 ? std::max(0.05, s.range_tolerance_sigmas * noise) : 0.0;
}

// Fraction-in-[0,1] bookkeeping shared by Eq. 2a and Eq. 8.
size_t flag_out_of_range(Image& ratio, std::vector<uint8_t>& valid, int exclude_top_rows,
                         double tol) {
    valid.assign(ratio.size(), 0);
    size_t flagged = 0;
    for (int j = 0; j < ratio.height; ++j)
        for (int i = 0; i < ratio.width; ++i) {
            const size_t k = static_cast<size_t>(j) * ratio.width + i;
            float& r = ratio.pixels[k];
            if (j < exclude_top_rows) {
                r = nanf_;
                continue;
            }
            if (std::isfinite(r) && r >= -tol && r <= 1 + tol)
                valid[k] = 1;
            else {
                r = nanf_;
                ++flagged;
            }
        }
    return flagged;
}

} // namespace

int XipSettings::rev() const {
    if (rev_px > 0)
        return rev_px % 2 ? rev_px : rev_px + 1;
    const double s = std::sqrt(10.0) * grain_size_px;
    const int n = static_cast<int>(std::lround(s));
    return n % 2 ? n : (s >= n ? n + 1 : n - 1);
}

double XipSettings::ball_radius() const {
    return ball_radius_px > 0 ? ball_radius_px
                              : double(std::lround(std::sqrt(10.0) * grain_size_px / 2));
}

XipReference xip_reference(const Image& I0, const XipSettings& s) {
    check_input(I0, "reference");
    if (!(s.mu_liquid_per_m > s.mu_solid_per_m))
        throw InputError("XIP needs mu_L > mu_S (liquid absorbing more, as Table 1); got mu_L = " +
                         std::to_string(s.mu_liquid_per_m) + " 1/m, mu_S = " +
                         std::to_string(s.mu_solid_per_m) + " 1/m");
    XipReference r;
    float top = 0;
    for (float v : I0.pixels)
        top = std::max(top, v);
    r.ball_scale = 65535.0 / top;
    rolling_pair(I0, s, r.ball_scale, r.I_min, r.I_max);
    r.I_L = scaled(r.I_min, s.r_L);
    r.I_S = scaled(r.I_max, s.r_S);
    const double dmu = s.mu_liquid_per_m - s.mu_solid_per_m;
    r.ratio = Image(I0.width, I0.height);
    double Lsum = 0, Lmin_sum = 0, csum = 0;
    size_t n = 0;
    for (int j = s.exclude_top_rows; j < I0.height; ++j)
        for (int i = 0; i < I0.width; ++i) {
            const size_t k = static_cast<size_t>(j) * I0.width + i;
            const double lnL = std::log(r.I_L.pixels[k]), lnS = std::log(r.I_S.pixels[k]);
            const double c = lnS - lnL;
            r.ratio.pixels[k] = c > 0 ? static_cast<float>((std::log(I0.pixels[k]) - lnL) / c) : nanf_;
            csum += c;
            Lsum += c / dmu;
            Lmin_sum += (std::log(r.I_min.pixels[k]) - lnL) / dmu;
            ++n;
        }
    if (!n)
        throw InputError("XIP: no rows left after excluding " + std::to_string(s.exclude_top_rows));
    r.L_alloy = Lsum / n;
    r.L_S_min = Lmin_sum / n;
    r.log_contrast = csum / n;
    r.ratio_noise = ratio_noise(r.ratio, s.exclude_top_rows);
    r.flagged = flag_out_of_range(r.ratio, r.valid, s.exclude_top_rows,
                                  range_tolerance(s, r.ratio_noise));
    double g = 0;
    size_t nv = 0;
    for (size_t k = 0; k < r.ratio.size(); ++k)
        if (r.valid[k]) {
            g += r.ratio.pixels[k];
            ++nv;
        }
    r.g_S = nv ? g / nv : NAN;
    r.g_rev = masked_box_mean(r.ratio, r.valid, s.rev() / 2);
    return r;
}

XipFrame xip_frame(const XipReference& ref, const Image& In, const XipSettings& s,
                   const Image* disp_px, double plate_m) {
    check_input(In, "deformed");
    if (!In.same_shape(ref.ratio))
        throw InputError("XIP: frame is " + std::to_string(In.width) + "x" +
                         std::to_string(In.height) + " px, reference " +
                         std::to_string(ref.ratio.width) + "x" + std::to_string(ref.ratio.height) +
                         " px");
    if (disp_px && !disp_px->same_shape(In))
        throw InputError("XIP: displacement field differs in size from the frame");
    const int w = In.width, h = In.height, rev = s.rev(), half = rev / 2;
    const double muL = s.mu_liquid_per_m, muS = s.mu_solid_per_m, dmu = muL - muS;
    XipFrame f;
    rolling_pair(In, s, ref.ball_scale, f.I_min, f.I_max);

    // Liquid pixels and s x s liquid pockets (criterion b), via a summed-area table.
    const int side = std::max(1, static_cast<int>(std::lround(0.2 * s.grain_size_px)));
    std::vector<int> sat(static_cast<size_t>(w + 1) * (h + 1), 0);
    const double tol = s.liquid_tolerance * ref.log_contrast;
    for (int j = 0; j < h; ++j) {
        int run = 0;
        for (int i = 0; i < w; ++i) {
            const size_t k = static_cast<size_t>(j) * w + i;
            run += std::log(In.pixels[k] / f.I_min.pixels[k]) < tol ? 1 : 0;
            sat[static_cast<size_t>(j + 1) * (w + 1) + i + 1] =
                sat[static_cast<size_t>(j) * (w + 1) + i + 1] + run;
        }
    }
    auto liquid_square = [&](int x0, int y0) { // top-left (x0, y0), side `side`
        const size_t W = w + 1;
        const int x1 = x0 + side, y1 = y0 + side;
        return sat[y1 * W + x1] - sat[y0 * W + x1] - sat[y1 * W + x0] + sat[y0 * W + x0] ==
               side * side;
    };
    const double uy_px = plate_m / s.pixel_size_m;
    const int y_first = s.exclude_top_rows;
    for (int cy = y_first + half; cy + half < h; cy += rev)
        for (int cx = half; cx + half < w; cx += rev) {
            const int x0 = cx - half, y0 = cy - half, x1 = cx + half, y1 = cy + half;
            double mean_disp = NAN;
            if (disp_px && uy_px > 0) {
                double sd = 0;
                for (int j = y0; j <= y1; ++j)
                    for (int i = x0; i <= x1; ++i)
                        sd += disp_px->at(i, j);
                mean_disp = sd / (double(rev) * rev);
            }
            bool pocket = false;
            for (int j = y0; !pocket && j + side - 1 <= y1; ++j)
                for (int i = x0; i + side - 1 <= x1; ++i)
                    if (liquid_square(i, j)) {
                        pocket = true;
                        break;
                    }
            ThicknessPoint p;
            p.x = cx;
            p.y = cy;
            double lnmin = 0, lnmax = 0;
            for (int j = y0; j <= y1; ++j)
                for (int i = x0; i <= x1; ++i) {
                    lnmin += std::log(ref.I_min.at(i, j) / f.I_min.at(i, j));
                    lnmax += std::log(ref.I_max.at(i, j) / f.I_max.at(i, j));
                }
            lnmin /= double(rev) * rev;
            lnmax /= double(rev) * rev;
            if (std::isfinite(mean_disp) && mean_disp < 0.05 * uy_px) {
                p.criterion = ThicknessCriterion::SmallDisplacement; // L_S,min^n = L_S,min^0
                p.thickness_m = ref.L_alloy + lnmin / muL;
            } else if (pocket) {
                p.criterion = ThicknessCriterion::LiquidInterstice; // L_S,min^n = 0
                p.thickness_m = ref.L_alloy + lnmin / muL + dmu * (0 - ref.L_S_min) / muL;
            } else if (std::isfinite(mean_disp) && mean_disp > 0.95 * uy_px && plate_m > 0.25e-3) {
                p.criterion = ThicknessCriterion::Compacted; // Eq. 6 (sign as physics requires)
                p.thickness_m = ref.L_alloy + lnmax / muS;
            } else {
                continue;
            }
            f.points.push_back(p);
        }
    std::vector<ScatteredPoint> sp;
    for (const auto& p : f.points)
        sp.push_back({p.x, p.y, p.thickness_m});
    f.thickness = interpolate_scattered(sp, w, h, ref.L_alloy);

    f.I_L = Image(w, h);
    f.ratio = Image(w, h);
    for (size_t k = 0; k < f.ratio.size(); ++k) {
        const double L = f.thickness.pixels[k];
        const double IL = ref.I_L.pixels[k] * std::exp(-muL * (L - ref.L_alloy));
        f.I_L.pixels[k] = static_cast<float>(IL);
        f.ratio.pixels[k] = static_cast<float>((std::log(In.pixels[k]) - std::log(IL)) / (L * dmu));
    }
    f.flagged = flag_out_of_range(f.ratio, f.valid, s.exclude_top_rows,
                                  range_tolerance(s, ratio_noise(f.ratio, s.exclude_top_rows)));
    f.g_rev = masked_box_mean(f.ratio, f.valid, half);
    f.eps_vol = Image(w, h);
    for (size_t k = 0; k < f.eps_vol.size(); ++k) {
        const float g0 = ref.g_rev.pixels[k], gn = f.g_rev.pixels[k];
        f.eps_vol.pixels[k] = (std::isfinite(g0) && std::isfinite(gn) && gn > 0) ? g0 / gn - 1 : nanf_;
    }
    return f;
}

} // namespace mush::analysis

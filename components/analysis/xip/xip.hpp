#pragma once
// X-ray intensity processing (paper section 2.2, Eqs. 2-9): solid fraction and volumetric strain
// fields from transmitted intensities.
//
// Reference frame (before deformation):
//   I_L^0 = r_L I_SL.min^0, I_S^0 = r_S I_SL.max^0       rolling-ball min/max images
//   L_S^0/L_alloy^0 = (ln I - ln I_L^0) / (ln I_S^0 - ln I_L^0)                    (2a)
//   g_S^0 = <L_S^0/L_alloy^0>_FOV, g_S,REV^0 = <.>_REV over pixels inside [0, 1]   (2b)
//   L_alloy^0 = <(ln I_S^0 - ln I_L^0)/(mu_L - mu_S)>_FOV                          (4a)
//   L_S,min^0 = <(ln I_SL.min^0 - ln I_L^0)/(mu_L - mu_S)>_FOV                      (4b)
// Frame n: thickness L_alloy^n at REV-sized windows meeting one of the three criteria,
//   (a) mean grain displacement < 0.05 u_y^n: Eq. 5 with L_S,min^n = L_S,min^0
//   (b) a liquid interstice >= 0.2 d x 0.2 d in the window: Eq. 5 with L_S,min^n = 0
//   (c) mean displacement > 0.95 u_y^n and u_y^n > 0.25 mm: Eq. 6 with I_S^n = r_S I_SL.max^n
// interpolated between the scattered points (thin-plate spline), then
//   I_L^n = I_L^0 exp(-mu_L (L_alloy^n - L_alloy^0))                                 (7)
//   L_S^n/L_alloy^n = (ln I^n - ln I_L^n) / (L_alloy^n (mu_L - mu_S)), g_S,REV^n    (8)
//   eps_vol^n = g_S,REV^0 / g_S,REV^n - 1                                            (9)
// Eq. 6 is used as physics requires, L^n = L^0 + (ln I_S^0 - ln I_S^n) / mu_S (the paper prints
// the opposite sign: a thicker sample transmits less).
// Sizes from the mean grain size d (px): REV = nearest odd of sqrt(10) d, rolling-ball radius
// round(sqrt(10) d / 2).
#include "image/image.hpp"
#include "xip/scattered_interpolation.hpp"

#include <cstdint>
#include <vector>

namespace mush::analysis {

struct XipSettings {
    double grain_size_px = 52;        // d (Table 2, 66% solid)
    double mu_liquid_per_m = 4910;    // Table 1
    double mu_solid_per_m = 2130;
    double r_L = 1.0, r_S = 1.0;      // multipliers on the rolling-ball min/max images
    int rev_px = 0;                   // 0: nearest odd of sqrt(10) d
    double ball_radius_px = 0;        // 0: round(sqrt(10) d / 2)
    bool presmooth = true;            // ImageJ's 3x3 mean before the rolling ball
    // Gaussian pre-smoothing (px) of the image the ball rolls on, in place of ImageJ's 3x3 mean
    // when > 0: with photon noise the min/max images follow the noise extremes, which biases
    // I_L down and I_S up (the bias the paper's r_L, r_S multipliers absorb by hand).
    double ball_presmooth_sigma_px = 1.0;
    // Pixels are flagged when L_S/L_alloy is outside [-t, 1 + t], t = this many robust standard
    // deviations of the pixel noise of the ratio (0: strictly [0, 1] as the paper writes it).
    // Photon noise alone pushes half of the pure-phase pixels out of [0, 1], and more of the
    // darker liquid ones, so strict exclusion biases g_S up; oxides and pores lie far outside.
    double range_tolerance_sigmas = 3.0;
    double pixel_size_m = 2.5e-6;
    // Liquid pixel for criterion (b): ln(I / I_SL.min) below this fraction of the FOV
    // solid-liquid log contrast.
    double liquid_tolerance = 0.15;
    int exclude_top_rows = 0;         // rows outside the sample (dose region), excluded

    int rev() const;
    double ball_radius() const;
};

struct XipReference {
    Image I_min, I_max;     // rolling-ball images of frame 0 (same scale as the input)
    Image I_L, I_S;         // r_L I_min, r_S I_max
    Image ratio;            // L_S^0 / L_alloy^0 per pixel (NaN outside [0, 1])
    std::vector<uint8_t> valid; // 1 where ratio is in [0, 1]
    Image g_rev;            // g_S,REV^0
    double g_S = 0;         // g_S^0 over the FOV
    double L_alloy = 0;     // m, Eq. 4a
    double L_S_min = 0;     // m, Eq. 4b
    double log_contrast = 0; // <ln I_S - ln I_L>_FOV
    size_t flagged = 0;     // pixels outside [0, 1] (beyond the noise tolerance)
    double ratio_noise = 0; // robust standard deviation of the per-pixel ratio noise
    double ball_scale = 1;  // grey scale the ball rolls on: 65535 / max(I^0) (counts, as ImageJ)
};

enum class ThicknessCriterion : uint8_t { SmallDisplacement = 1, LiquidInterstice = 2, Compacted = 3 };

struct ThicknessPoint {
    double x = 0, y = 0;    // px, window centre
    double thickness_m = 0;
    ThicknessCriterion criterion = ThicknessCriterion::LiquidInterstice;
};

struct XipFrame {
    Image I_min, I_max;
    std::vector<ThicknessPoint> points;
    Image thickness;        // L_alloy^n, m
    Image I_L;              // Eq. 7
    Image ratio;            // L_S^n / L_alloy^n (NaN outside [0, 1])
    std::vector<uint8_t> valid;
    Image g_rev;            // g_S,REV^n
    Image eps_vol;          // Eq. 9
    size_t flagged = 0;
};

// Frame 0. The input is transmitted intensity (counts or normalised; only ratios are used).
XipReference xip_reference(const Image& I0, const XipSettings& s);

// Robust standard deviation of a ratio image's per-pixel noise (its residual to the 3x3 median,
// rows from exclude_top_rows on): what the [0, 1] range tolerance is in units of.
double ratio_noise(const Image& ratio, int exclude_top_rows);

// Frame n. `displacement_px` (grain displacement magnitude per pixel, px, e.g. from DIC) and
// `plate_displacement_m` (u_y^n) enable criteria (a) and (c); without them only (b) is used.
XipFrame xip_frame(const XipReference& ref, const Image& In, const XipSettings& s,
                   const Image* displacement_px = nullptr, double plate_displacement_m = 0);

} // namespace mush::analysis

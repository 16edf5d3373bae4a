// imaging.xip_roundtrip: radiographs synthesised (Eq. 1, column grains) from a known grain state
// and from the same grains after a known deformation (centres displaced by a smooth field with
// +-14% divergence, sample thickness changed by up to 3%), through a detector with blur, photon
// and read noise, dark current, flat-field pattern and dose drift, normalised with dark, open
// beam and a window-only dose region, are processed back by XIP (Eqs. 2-9). g_S^0 must come back
// within 0.01 of the true area fraction and the volumetric strain map within 0.02 RMS of the
// truth computed from grain areas (the same REV averaging of the exact grain coverage).
#include "normalize/normalize.hpp"
#include "synth/detector.hpp"
#include "synth/radiograph.hpp"
#include "synth/rasterize.hpp"
#include "validation/cases.hpp"
#include "xip/xip.hpp"
#include "image/filters.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>

namespace mush::analysis::validation_cases {
namespace {

struct Scene {
    ImagingGeometry geo;
    SampleModel sample;
    DetectorModel det;
    int dose_rows = 32;
    double d_px = 52; // Table 2, 66% solid
};

Image averaged(int n, const std::function<Image(int)>& make) {
    Image acc = make(0);
    for (int k = 1; k < n; ++k) {
        const Image im = make(k);
        for (size_t i = 0; i < acc.size(); ++i)
            acc.pixels[i] += im.pixels[i];
    }
    for (float& v : acc.pixels)
        v /= n;
    return acc;
}

// Raw exposure of a grain state at frame k, normalised as a beamline does it.
Image radiograph(const Scene& sc, const GrainState& g, const Image* thickness, int frame,
                 double dose_reference, double* dose_mean) {
    const Image ls = solid_path_length(g, sc.geo, sc.sample, thickness);
    const Image ideal = transmitted_intensity(ls, sc.sample, thickness);
    const Image raw = expose(ideal, sc.det, frame);
    const int w = sc.geo.width, h = sc.geo.height;
    const Image dark = averaged(8, [&](int k) { return dark_image(w, h, sc.det, 100 * frame + k); });
    // Eight realisations of the open beam taken before the sequence (frame 0's dose, as a
    // beamline takes it and as the experiments' members do): until session 29 it was one
    // image at the normalised frame eight times, so the dose drift cancelled inside (I - D) /
    // (O - D) and the dose correction was never tested, at sqrt(8) the documented noise.
    const Image open = averaged(
        8, [&](int k) { return open_beam_image(w, h, sc.sample.incident_counts, sc.det, 0, k); });
    NormalizationSettings ns;
    ns.dose_region = {0, 0, w, sc.dose_rows};
    ns.dose_reference = dose_reference;
    NormalizationReport rep;
    Image t = normalize_intensity(raw, dark, open, ns, &rep);
    if (dose_mean)
        *dose_mean = rep.dose_region_mean;
    return t;
}

struct Outcome {
    double g_true = 0, g_xip = 0, rms = 0, L0 = 0, L_true = 0, t_max = 0, thick_rms = 0;
    size_t evaluated = 0, interior = 0, grains = 0, flagged0 = 0, flaggedn = 0;
    int counts[4] = {0, 0, 0, 0};
    int rev = 0;
    double ball = 0;
};

Outcome run_scene(bool effects) {
                Scene sc;
    sc.geo.width = 1024;
    sc.geo.height = 1024 + sc.dose_rows;
    sc.geo.pixel_size_m = 2.5e-6;
    sc.sample.window_only_rows = sc.dose_rows;
    sc.det.blur_sigma_px = 1.0;
    sc.det.poisson = true;
    sc.det.read_noise_counts = 5;
    sc.det.dark_counts = 200;
    sc.det.flat_amplitude = 0.05;
    sc.det.dose_drift_per_frame = -0.002;
    sc.det.seed = 2026;
    if (!effects) {
        sc.det.blur_sigma_px = 0;
        sc.det.poisson = false;
        sc.det.read_noise_counts = 0;
    }
    const double p = sc.geo.pixel_size_m;
    const double W = sc.geo.width * p, H = 1024 * p, R = sc.d_px / 2 * p;
    // Grains over the FOV and a margin of 3 grains, so grains move in and out.
    GrainState g0 = random_disks(W + 6 * 2 * R, H + 6 * 2 * R, R, 0.2, 0.52, 99);
    for (size_t k = 0; k < g0.size(); ++k) {
        g0.x[k] -= 6 * R;
        g0.y[k] -= 6 * R;
    }
    const double A = 0.07, L = W;
    auto disp = [&](double x, double y, double& dx, double& dy) {
        dx = A * L / (2 * M_PI) * std::sin(2 * M_PI * x / L);
        dy = A * L / (2 * M_PI) * std::sin(2 * M_PI * y / L);
    };
    const GrainState gn = displaced(g0, disp);
    // Frame-n thickness: +-3% smooth change; frame 0 uniform.
    Image thick(sc.geo.width, sc.geo.height);
    for (int j = 0; j < sc.geo.height; ++j)
        for (int i = 0; i < sc.geo.width; ++i)
            thick.at(i, j) = static_cast<float>(
                sc.sample.thickness_m *
                (1 + 0.03 * std::cos(2 * M_PI * i / sc.geo.width) *
                         std::sin(M_PI * j / sc.geo.height)));

                double dose0 = 0;
    const Image I0 = radiograph(sc, g0, nullptr, 0, NAN, &dose0);
    const Image In = radiograph(sc, gn, &thick, 5, dose0, nullptr);

    XipSettings xs;
    xs.grain_size_px = sc.d_px;
    xs.mu_liquid_per_m = sc.sample.mu_liquid_per_m;
    xs.mu_solid_per_m = sc.sample.mu_solid_per_m;
    xs.pixel_size_m = p;
    xs.exclude_top_rows = sc.dose_rows;
    const XipReference ref = xip_reference(I0, xs);
    // Displacement magnitude per pixel (px) and u_y^n: what DIC would give.
    Image dmag(sc.geo.width, sc.geo.height);
    double umax = 0;
    for (int j = 0; j < sc.geo.height; ++j)
        for (int i = 0; i < sc.geo.width; ++i) {
            double dx, dy;
            disp(sc.geo.x_m(i), sc.geo.y_m(j), dx, dy);
            dmag.at(i, j) = static_cast<float>(std::hypot(dx, dy) / p);
            umax = std::max(umax, std::hypot(dx, dy));
        }
    const XipFrame fr = xip_frame(ref, In, xs, &dmag, umax);

    // Truth from grain areas.
    const Image c0 = grain_coverage(g0, sc.geo), cn = grain_coverage(gn, sc.geo);
    std::vector<uint8_t> inside(c0.size(), 0);
    for (int j = sc.dose_rows; j < sc.geo.height; ++j)
        for (int i = 0; i < sc.geo.width; ++i)
            inside[static_cast<size_t>(j) * sc.geo.width + i] = 1;
    const int half = xs.rev() / 2;
    const Image t0 = masked_box_mean(c0, inside, half);
    const Image tn = masked_box_mean(cn, inside, half);
    double gtrue = 0;
    size_t n = 0;
    for (size_t k = 0; k < c0.size(); ++k)
        if (inside[k]) {
            gtrue += c0.pixels[k];
            ++n;
        }
    gtrue /= n;
    double s2 = 0, tmax = 0, th2 = 0;
    size_t m = 0, mt = 0;
    for (int j = sc.dose_rows + half; j < sc.geo.height - half; ++j)
        for (int i = half; i < sc.geo.width - half; ++i) {
            const size_t k = static_cast<size_t>(j) * sc.geo.width + i;
            const double et = t0.pixels[k] / tn.pixels[k] - 1;
            const double e = fr.eps_vol.pixels[k];
            tmax = std::max(tmax, std::fabs(et));
            th2 += std::pow(fr.thickness.pixels[k] - thick.pixels[k], 2);
            ++mt;
            if (!std::isfinite(e))
                continue;
            s2 += (e - et) * (e - et);
            ++m;
        }
    Outcome o;
    o.g_true = gtrue;
    o.g_xip = ref.g_S;
    o.rms = m ? std::sqrt(s2 / m) : NAN;
    o.L0 = ref.L_alloy;
    o.L_true = sc.sample.thickness_m;
    o.t_max = tmax;
    o.thick_rms = std::sqrt(th2 / mt);
    o.evaluated = m;
    o.interior = mt;
    o.grains = g0.size();
    o.flagged0 = ref.flagged;
    o.flaggedn = fr.flagged;
    for (const auto& pt : fr.points)
        o.counts[static_cast<int>(pt.criterion)]++;
    o.rev = xs.rev();
    o.ball = xs.ball_radius();
    return o;
}

} // namespace

mush::validation::Case xip_roundtrip() {
    return {"imaging.xip_roundtrip",
            "synthetic radiographs (noise, blur) -> XIP: g_S^0 and volumetric strain vs truth",
            [] {
                using mush::validation::Metric;
                const Outcome o = run_scene(true), clean = run_scene(false);
                mush::validation::CaseResult r;
                r.metrics.push_back(Metric::within("g_S^0", o.g_xip, o.g_true, 0.01, "1"));
                r.metrics.push_back(
                    Metric::at_most("eps_vol RMS error vs grain-area truth", o.rms, 0.02, "1"));
                r.metrics.push_back(
                    Metric::within("L_alloy^0 (Eq. 4a)", o.L0, o.L_true, 0.1 * o.L_true, "m"));
                r.metrics.push_back(Metric::at_least("eps_vol pixels evaluated", double(o.evaluated),
                                                     0.95 * o.interior, "1"));
                r.metrics.push_back(Metric::within("g_S^0 without noise and blur", clean.g_xip,
                                                   clean.g_true, 0.002, "1"));
                r.metrics.push_back(Metric::at_most("eps_vol RMS without noise and blur",
                                                    clean.rms, 0.01, "1"));
                char b[400];
                std::snprintf(b, sizeof b,
                              "%zu grains, true g_S^0 %.4f, XIP %.4f (clean %.4f); true |eps_vol| "
                              "up to %.3f; thickness points a/b/c = %d/%d/%d, thickness RMS error "
                              "%.2f um (clean %.2f um); REV %d px, ball %.0f px; flagged px frame "
                              "0: %zu, frame n: %zu",
                              o.grains, o.g_true, o.g_xip, clean.g_xip, o.t_max, o.counts[1],
                              o.counts[2], o.counts[3], 1e6 * o.thick_rms, 1e6 * clean.thick_rms,
                              o.rev, o.ball, o.flagged0, o.flaggedn);
                r.notes.push_back(b);
                return r;
            }};
}

} // namespace mush::analysis::validation_cases

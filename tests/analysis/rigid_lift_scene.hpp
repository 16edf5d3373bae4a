#pragma once
// A radiography sequence whose motion is known, for tests of analyse_experiment: 120 x 200 px
// of 10 um, overlapping grains of 130 um (13 px) at a solid fraction of about 0.6 from the
// plate's face (10 px above the bottom edge) to `top_gap_rows` below the top edge, lifted as a
// rigid body 5 px per frame for 5 frames (25 px, 1.9 d), so no grain moves relative to another
// and the pack's volume does not change. Rendered as mush synth-experiment renders (blur,
// photon and read noise, dark current, flat field); the stage may drift and fiducial markers
// may be drawn (`d.fiducials`, empty unless a test sets them).
#include "experiment/radiograph_experiment.hpp"
#include "synth/detector.hpp"
#include "synth/fiducials.hpp"
#include "synth/radiograph.hpp"

#include <cmath>
#include <random>

namespace mush::analysis::test {

struct RigidLiftScene {
    ExperimentDeclaration d;
    ImagingGeometry geo;
    SampleModel s;
    DetectorModel det;
    GrainState pack;
    int frames = 6;

    RigidLiftScene(int window_only_rows, int top_gap_rows) {
        d.pixel_size_m = 10e-6;
        d.window_only_rows = window_only_rows;
        d.frame_interval_s = 1;
        d.plate_speed_m_per_s = 5 * d.pixel_size_m;
        d.mean_grain_size_m = 130e-6;
        d.plate_x_min_m = 0.3e-3;
        d.plate_x_max_m = 0.9e-3;
        d.plate_y_m = 10 * d.pixel_size_m;
        const int W = 120, H = 200;
        geo.width = W;
        geo.height = H;
        geo.pixel_size_m = d.pixel_size_m;
        geo.supersample = 2;
        s.window_only_rows = d.window_only_rows;
        const double r = 0.5 * d.mean_grain_size_m;
        const double y_lo = d.plate_y_m + r, y_hi = (H - top_gap_rows) * d.pixel_size_m - r;
        std::mt19937 rng(5);
        std::uniform_real_distribution<double> ux(-r, W * d.pixel_size_m + r), uy(y_lo, y_hi);
        const int n = int(0.92 * (W * d.pixel_size_m + 2 * r) * (y_hi - y_lo) / (M_PI * r * r));
        for (int i = 0; i < n; ++i) {
            pack.x.push_back(ux(rng));
            pack.y.push_back(uy(rng));
            pack.r.push_back(r);
        }
        det.blur_sigma_px = 1;
        det.poisson = true;
        det.read_noise_counts = 5;
        det.dark_counts = 200;
        det.flat_amplitude = 0.03;
    }
    // Raw frames; the stage drifts by (drift_x, drift_y) m per frame (y up).
    ImageStack raw(double drift_x = 0, double drift_y = 0) const {
        ImageStack st;
        for (int k = 0; k < frames; ++k) {
            GrainState g = pack;
            for (double& y : g.y)
                y += k * d.plate_speed_m_per_s * d.frame_interval_s;
            const ImagingGeometry gk = drifted(geo, drift_x, drift_y, k);
            Image I = transmitted_intensity(solid_path_length(g, gk, s), s);
            apply_fiducials(I, gk, geo, d.fiducials);
            st.push(expose(I, det, k));
        }
        return st;
    }
    Image dark() const { return dark_image(geo.width, geo.height, det, 0); }
    Image open() const { return open_beam_image(geo.width, geo.height, s.incident_counts, det, 0); }
};

} // namespace mush::analysis::test

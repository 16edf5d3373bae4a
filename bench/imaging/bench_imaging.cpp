// Imaging benchmarks at the paper's scale (2048 x 2048 px, d = 52 px: Table 2, 66% solid).
// Prints wall times, the goals, and the ratio of the 2-thread time to a 1-thread baseline
// measured in the same run (parallel efficiency), so numbers from different machines compare.
#include "dic/correlate.hpp"
#include "common/run_directory.hpp"
#include "image/filters.hpp"
#include "synth/detector.hpp"
#include "synth/radiograph.hpp"
#include "synth/speckle.hpp"
#include "xip/xip.hpp"

#include <cmath>
#include <cstdio>
#include <omp.h>

using namespace mush::analysis;

namespace {

template <typename F>
double best_of(int n, F f) {
    double best = 1e300;
    for (int i = 0; i < n; ++i) {
        const double t0 = mush::wall_seconds();
        f();
        best = std::min(best, mush::wall_seconds() - t0);
    }
    return best;
}

} // namespace

int main() {
    const int threads = omp_get_max_threads();
    ImagingGeometry geo;
    geo.width = geo.height = 2048;
    geo.pixel_size_m = 2.5e-6;
    const double d_px = 52, r = d_px / 2 * geo.pixel_size_m;
    const double W = geo.width * geo.pixel_size_m;
    GrainState g0 = random_disks(W + 8 * r, W + 8 * r, r, 0.2, 0.5, 7);
    for (size_t k = 0; k < g0.size(); ++k) {
        g0.x[k] -= 4 * r;
        g0.y[k] -= 4 * r;
    }
    // Frame n: grains pushed up by up to 12 px (one frame at 30 um/s, 1 fps) with shear.
    const GrainState gn = displaced(g0, [&](double x, double y, double& dx, double& dy) {
        dx = 0.002 * (y - W / 2);
        dy = 30e-6 * (1 - 0.5 * y / W) + 0.003 * (x - W / 2);
    });

    // --- DIC: speckle pair (grains in random grey, blurred like an optical system)
    SpeckleSettings sp;
    const Image ref = gaussian_blur(render_speckle(g0, geo, sp), 1.0);
    const Image def = gaussian_blur(render_speckle(gn, geo, sp), 1.0);
    DicSettings s;
    s.subset = paper_subset_px(d_px);
    s.step = paper_step_px(d_px);
    s.guess_v = -9;
    s.search_radius = 12;
    DicStats st;
    const double t_dic = best_of(3, [&] { correlate(ref, def, s, &st); });
    omp_set_num_threads(1);
    const double t_dic1 = best_of(1, [&] { correlate(ref, def, s); });
    omp_set_num_threads(threads);
    std::printf("DIC 2048x2048, subset %d px, step %d px: %zu points (%zu valid, %.2f GN "
                "iterations/point, mean ZNCC %.4f)\n",
                s.subset, s.step, st.points, st.valid, st.mean_iterations, st.mean_zncc);
    std::printf("  %d threads: %.3f s (goal < 2 s on 2 threads: %s); 1 thread %.3f s; "
                "speed-up %.2f\n",
                threads, t_dic, t_dic < 2 ? "met" : "NOT met", t_dic1, t_dic1 / t_dic);

    // --- XIP: radiographs of the two states with noise and blur
    SampleModel sm;
    DetectorModel det;
    det.poisson = true;
    det.blur_sigma_px = 1;
    det.read_noise_counts = 5;
    const Image I0 = expose(transmitted_intensity(solid_path_length(g0, geo, sm), sm), det, 0);
    const Image In = expose(transmitted_intensity(solid_path_length(gn, geo, sm), sm), det, 1);
    XipSettings xs;
    xs.grain_size_px = d_px;
    XipReference xr;
    const double t_ref = best_of(3, [&] { xr = xip_reference(I0, xs); });
    XipFrame xf;
    const double t_frame = best_of(3, [&] { xf = xip_frame(xr, In, xs); });
    omp_set_num_threads(1);
    const double t_frame1 = best_of(1, [&] { xip_frame(xr, In, xs); });
    omp_set_num_threads(threads);
    std::printf("XIP 2048x2048, REV %d px, ball %.0f px: g_S^0 = %.4f, %zu thickness points\n",
                xs.rev(), xs.ball_radius(), xr.g_S, xf.points.size());
    std::printf("  reference frame (Eqs. 2-4): %.3f s; frame n (Eqs. 5-9): %.3f s on %d threads "
                "(goal < 1 s: %s); 1 thread %.3f s; speed-up %.2f\n",
                t_ref, t_frame, threads, t_frame < 1 ? "met" : "NOT met", t_frame1,
                t_frame1 / t_frame);
    return 0;
}

#include "dic/correlate.hpp"

#include "common/error.hpp"
#include "common/run_directory.hpp"
#include "dic/bspline_image.hpp"
#include "dic/strain.hpp"
#include "dic/subset_correlator.hpp"
#include "image/filters.hpp"

#include <algorithm>
#include <memory>
#include <omp.h>

namespace mush::analysis {

DicField make_grid(int w, int h, const DicSettings& s) {
    if (s.subset < 5 || s.subset % 2 == 0)
        throw InputError("DIC subset " + std::to_string(s.subset) +
                         " px: must be an odd number of pixels >= 5");
    if (s.step < 1)
        throw InputError("DIC step " + std::to_string(s.step) + " px: must be >= 1");
    const int first = s.subset / 2 + s.margin;
    const int last_x = w - 1 - first, last_y = h - 1 - first;
    if (last_x < first || last_y < first)
        throw InputError("DIC subset " + std::to_string(s.subset) + " px does not fit in a " +
                         std::to_string(w) + "x" + std::to_string(h) + " px image");
    DicField f;
    f.x0 = first;
    f.y0 = first;
    f.step = s.step;
    f.step_y = s.step_y > 0 ? s.step_y : s.step;
    f.subset = s.subset;
    f.resize((last_x - first) / f.step + 1, (last_y - first) / f.step_y + 1);
    return f;
}

DicField correlate(const Image& ref, const Image& def, const DicSettings& s, DicStats* stats) {
    const double t0 = wall_seconds();
    if (!ref.same_shape(def))
        throw InputError("DIC images differ in size: reference " + std::to_string(ref.width) +
                         "x" + std::to_string(ref.height) + " px, deformed " +
                         std::to_string(def.width) + "x" + std::to_string(def.height) + " px");
    DicField f = make_grid(ref.width, ref.height, s);
    if (s.prefilter_sigma_px > 0) {
        DicSettings plain = s;
        plain.prefilter_sigma_px = 0;
        return correlate(gaussian_blur(ref, s.prefilter_sigma_px),
                         gaussian_blur(def, s.prefilter_sigma_px), plain, stats);
    }
    Image gx, gy;
    {
        const BSplineImage refs(ref);
        reference_gradients(refs, gx, gy);
    }
    const BSplineImage defs(def);
    const int nthreads = omp_get_max_threads();
    std::vector<std::unique_ptr<SubsetCorrelator>> corr(nthreads);
    for (auto& c : corr)
        c = std::make_unique<SubsetCorrelator>(ref, gx, gy, def, defs, s);

    const size_t n = f.size();
    std::vector<uint8_t> state(n, 0); // 0 unsolved, 1 valid, 2 rejected, 3 queued
    std::vector<uint8_t> searched(n, 0);
    auto accept = [&](size_t k, const SubsetResult& r) {
        f.warp[k] = r.warp;
        f.quality[k] = std::max(0.0, r.zncc);
        f.iterations[k] = r.iterations;
        if (r.converged && r.zncc >= s.min_zncc) {
            f.u[k] = r.warp.u;
            f.v[k] = r.warp.v;
            state[k] = 1;
        } else {
            state[k] = 2;
        }
    };

    // Seed: the centre point, then points spread over the grid until one correlates well.
    std::vector<size_t> seeds;
    for (int a : {2, 1, 3})
        for (int b : {2, 1, 3})
            seeds.push_back(f.index(std::min(f.nx - 1, a * f.nx / 4), std::min(f.ny - 1, b * f.ny / 4)));
    std::vector<size_t> frontier;
    for (size_t k : seeds) {
        if (state[k])
            continue;
        const int i = static_cast<int>(k % f.nx), j = static_cast<int>(k / f.nx);
        SubsetResult r =
            corr[0]->search_and_refine(f.x(i), f.y(j), s.guess_u, s.guess_v, s.search_radius);
        searched[k] = 1;
        accept(k, r);
        if (state[k] == 1) {
            frontier.push_back(k);
            break;
        }
    }

    std::vector<size_t> next;
    std::vector<SubsetResult> results;
    auto enqueue_neighbours = [&](size_t k, std::vector<size_t>& out) {
        const int i = static_cast<int>(k % f.nx), j = static_cast<int>(k / f.nx);
        const int di[4] = {1, -1, 0, 0}, dj[4] = {0, 0, 1, -1};
        for (int q = 0; q < 4; ++q) {
            const int ii = i + di[q], jj = j + dj[q];
            if (ii < 0 || jj < 0 || ii >= f.nx || jj >= f.ny)
                continue;
            const size_t kk = f.index(ii, jj);
            if (state[kk] == 0) {
                state[kk] = 3;
                out.push_back(kk);
            }
        }
    };
    while (!frontier.empty()) {
        next.clear();
        for (size_t k : frontier)
            enqueue_neighbours(k, next);
        std::sort(next.begin(), next.end());
        results.assign(next.size(), SubsetResult{});
#pragma omp parallel for schedule(dynamic, 1)
        for (size_t q = 0; q < next.size(); ++q) {
            SubsetCorrelator& c = *corr[omp_get_thread_num()];
            const size_t k = next[q];
            const int i = static_cast<int>(k % f.nx), j = static_cast<int>(k / f.nx);
            // Best solved 8-neighbour (solved in an earlier round: state 1).
            double best = -2;
            size_t from = k;
            for (int dj = -1; dj <= 1; ++dj)
                for (int di = -1; di <= 1; ++di) {
                    const int ii = i + di, jj = j + dj;
                    if ((!di && !dj) || ii < 0 || jj < 0 || ii >= f.nx || jj >= f.ny)
                        continue;
                    const size_t kk = f.index(ii, jj);
                    if (state[kk] == 1 && f.quality[kk] > best) {
                        best = f.quality[kk];
                        from = kk;
                    }
                }
            const int fi = static_cast<int>(from % f.nx), fj = static_cast<int>(from / f.nx);
            const Warp guess = f.warp[from].shifted(f.x(i) - f.x(fi), f.y(j) - f.y(fj));
            SubsetResult r = c.refine(f.x(i), f.y(j), guess);
            if (!r.converged || r.zncc < s.min_zncc) {
                SubsetResult r2 = c.search_and_refine(f.x(i), f.y(j), guess.u, guess.v,
                                                      s.search_radius);
                searched[k] = 1;
                if (r2.converged && (!r.converged || r2.zncc > r.zncc))
                    r = r2;
            }
            results[q] = r;
        }
        frontier.clear();
        for (size_t q = 0; q < next.size(); ++q) {
            accept(next[q], results[q]);
            if (state[next[q]] == 1)
                frontier.push_back(next[q]);
        }
    }
    compute_strains(f, s.strain_window);
    if (stats) {
        stats->points = n;
        stats->valid = f.valid_count();
        stats->searched = static_cast<size_t>(std::count(searched.begin(), searched.end(), 1));
        double it = 0, z = 0;
        for (size_t k = 0; k < n; ++k)
            if (f.valid(k)) {
                it += f.iterations[k];
                z += f.quality[k];
            }
        stats->mean_iterations = stats->valid ? it / stats->valid : 0;
        stats->mean_zncc = stats->valid ? z / stats->valid : 0;
        stats->wall_s = wall_seconds() - t0;
    }
    return f;
}

} // namespace mush::analysis

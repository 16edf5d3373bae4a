#include "contact/neighbour_search.hpp"

#include <algorithm>
#include <cmath>
#include <omp.h>

namespace mush::dem {

std::vector<CirclePair> find_circle_pairs(const Circles& c, double skin) {
    const size_t n = c.size();
    if (n < 2)
        return {};
    double r_max = 0;
    Vec2 lo = c.position[0], hi = c.position[0];
    for (size_t k = 0; k < n; ++k) {
        r_max = std::max(r_max, c.radius[k]);
        lo = lo.cwiseMin(c.position[k]);
        hi = hi.cwiseMax(c.position[k]);
    }
    // Cells at least as wide as the largest reach: neighbours are in the 3x3 stencil.
    const double cell = 2 * r_max + skin;
    const auto nx = int64_t(std::floor((hi.x() - lo.x()) / cell)) + 1;
    const auto ny = int64_t(std::floor((hi.y() - lo.y()) / cell)) + 1;
    const int64_t ncell = nx * ny;
    std::vector<int32_t> cell_of(n), start(size_t(ncell) + 1, 0), sorted(n);
    for (size_t k = 0; k < n; ++k) {
        const auto ix = int64_t((c.position[k].x() - lo.x()) / cell);
        const auto iy = int64_t((c.position[k].y() - lo.y()) / cell);
        cell_of[k] = int32_t(std::min(iy, ny - 1) * nx + std::min(ix, nx - 1));
        ++start[size_t(cell_of[k]) + 1];
    }
    for (int64_t q = 0; q < ncell; ++q)
        start[size_t(q) + 1] += start[size_t(q)];
    {
        std::vector<int32_t> fill(start.begin(), start.end() - 1);
        for (size_t k = 0; k < n; ++k)
            sorted[size_t(fill[size_t(cell_of[k])]++)] = int32_t(k);
    }

    const int nthreads = omp_get_max_threads();
    std::vector<std::vector<CirclePair>> found(static_cast<size_t>(nthreads));
#pragma omp parallel
    {
        auto& mine = found[size_t(omp_get_thread_num())];
#pragma omp for schedule(static)
        for (int64_t q = 0; q < ncell; ++q) {
            const int64_t qx = q % nx, qy = q / nx;
            // Half stencil: own cell and four forward neighbours, so each pair is seen once.
            static constexpr int dxs[5] = {0, 1, -1, 0, 1};
            static constexpr int dys[5] = {0, 0, 1, 1, 1};
            for (int s = 0; s < 5; ++s) {
                const int64_t px = qx + dxs[s], py = qy + dys[s];
                if (px < 0 || px >= nx || py >= ny)
                    continue;
                const int64_t p = py * nx + px;
                for (int32_t a = start[size_t(q)]; a < start[size_t(q) + 1]; ++a) {
                    const int32_t i = sorted[size_t(a)];
                    const int32_t b0 = (s == 0) ? a + 1 : start[size_t(p)];
                    for (int32_t b = b0; b < start[size_t(p) + 1]; ++b) {
                        const int32_t j = sorted[size_t(b)];
                        if (c.body[size_t(i)] == c.body[size_t(j)])
                            continue;
                        const double reach = c.radius[size_t(i)] + c.radius[size_t(j)] + skin;
                        if ((c.position[size_t(i)] - c.position[size_t(j)]).squaredNorm() <
                            reach * reach)
                            mine.push_back(i < j ? CirclePair{i, j} : CirclePair{j, i});
                    }
                }
            }
        }
    }
    std::vector<CirclePair> pairs;
    for (auto& f : found)
        pairs.insert(pairs.end(), f.begin(), f.end());
    std::sort(pairs.begin(), pairs.end(),
              [](const CirclePair& x, const CirclePair& y) { return x.key() < y.key(); });
    return pairs;
}

} // namespace mush::dem

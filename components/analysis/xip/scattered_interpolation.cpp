#include "xip/scattered_interpolation.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>

namespace mush::analysis {
namespace {
double tps_kernel(double r2) { return r2 > 0 ? 0.5 * r2 * std::log(r2) : 0.0; }
} // namespace

Image interpolate_scattered(const std::vector<ScatteredPoint>& pts, int w, int h, double fallback,
                            double smoothing, int lattice) {
    const int n = static_cast<int>(pts.size());
    if (n < 3) {
        double m = fallback;
        if (n) {
            m = 0;
            for (const auto& p : pts)
                m += p.value / n;
        }
        return Image(w, h, static_cast<float>(m));
    }
    // Coordinates scaled to ~[0, 1] keep the system well conditioned.
    const double scale = 1.0 / std::max(w, h);
    Eigen::MatrixXd A = Eigen::MatrixXd::Zero(n + 3, n + 3);
    Eigen::VectorXd b = Eigen::VectorXd::Zero(n + 3);
    for (int i = 0; i < n; ++i) {
        for (int j = 0; j < n; ++j) {
            const double dx = (pts[i].x - pts[j].x) * scale, dy = (pts[i].y - pts[j].y) * scale;
            A(i, j) = tps_kernel(dx * dx + dy * dy);
        }
        A(i, i) += smoothing;
        A(i, n) = A(n, i) = 1;
        A(i, n + 1) = A(n + 1, i) = pts[i].x * scale;
        A(i, n + 2) = A(n + 2, i) = pts[i].y * scale;
        b[i] = pts[i].value;
    }
    const Eigen::VectorXd c = A.fullPivLu().solve(b);
    auto eval = [&](double x, double y) {
        double v = c[n] + c[n + 1] * x * scale + c[n + 2] * y * scale;
        for (int i = 0; i < n; ++i) {
            const double dx = (x - pts[i].x) * scale, dy = (y - pts[i].y) * scale;
            v += c[i] * tps_kernel(dx * dx + dy * dy);
        }
        return v;
    };
    const int lx = (w - 1) / lattice + 2, ly = (h - 1) / lattice + 2;
    std::vector<double> lat(static_cast<size_t>(lx) * ly);
#pragma omp parallel for schedule(static)
    for (int j = 0; j < ly; ++j)
        for (int i = 0; i < lx; ++i)
            lat[static_cast<size_t>(j) * lx + i] = eval(double(i) * lattice, double(j) * lattice);
    Image out(w, h);
#pragma omp parallel for schedule(static)
    for (int y = 0; y < h; ++y) {
        const int j = y / lattice;
        const double ty = double(y - j * lattice) / lattice;
        for (int x = 0; x < w; ++x) {
            const int i = x / lattice;
            const double tx = double(x - i * lattice) / lattice;
            const size_t k = static_cast<size_t>(j) * lx + i;
            out.at(x, y) = static_cast<float>(
                (1 - ty) * ((1 - tx) * lat[k] + tx * lat[k + 1]) +
                ty * ((1 - tx) * lat[k + lx] + tx * lat[k + lx + 1]));
        }
    }
    return out;
}

} // namespace mush::analysis

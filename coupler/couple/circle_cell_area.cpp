#include "circle_cell_area.hpp"

#include <algorithm>
#include <cmath>

namespace mush::coupler {

namespace {
// g(x) = area of the disc (centre 0, radius r) left of the vertical line X = x, upper half only
// doubled is not needed: g integrates h(t) = sqrt(r^2 - t^2) from -r to x.
double g(double x, double r) {
    x = std::clamp(x, -r, r);
    return 0.5 * (x * std::sqrt(std::max(0.0, r * r - x * x)) + r * r * std::asin(x / r)) +
           0.25 * M_PI * r * r;
}

// G(x, y) = integral from -r to x of clamp(y, -h(t), h(t)) dt.
double G(double x, double y, double r) {
    x = std::clamp(x, -r, r);
    double s = y >= 0 ? 1.0 : -1.0, a = std::fabs(y);
    if (a >= r)
        return s * g(x, r);
    double xc = std::sqrt(r * r - a * a);
    if (x <= -xc)
        return s * g(x, r);
    if (x <= xc)
        return s * g(-xc, r) + y * (x + xc);
    return s * g(-xc, r) + y * 2.0 * xc + s * (g(x, r) - g(xc, r));
}
} // namespace

double circle_rectangle_area(double cx, double cy, double r, double x0, double x1, double y0,
                             double y1) {
    if (r <= 0 || x1 <= x0 || y1 <= y0)
        return 0.0;
    x0 -= cx;
    x1 -= cx;
    y0 -= cy;
    y1 -= cy;
    if (x0 >= r || x1 <= -r || y0 >= r || y1 <= -r)
        return 0.0;
    // The length of the vertical chord inside [y0, y1] is clamp(y1) - clamp(y0).
    double a = (G(x1, y1, r) - G(x0, y1, r)) - (G(x1, y0, r) - G(x0, y0, r));
    return std::max(0.0, a);
}

void circle_grid_areas(double cx, double cy, double r, const std::vector<double>& xs,
                       const std::vector<double>& ys, std::vector<double>& out) {
    GridAreaScratch scratch;
    circle_grid_areas(cx, cy, r, xs, ys, out, scratch);
}

void circle_grid_areas(double cx, double cy, double r, const std::vector<double>& xs,
                       const std::vector<double>& ys, std::vector<double>& out,
                       GridAreaScratch& sc) {
    out.assign((xs.size() - 1) * (ys.size() - 1), 0.0);
    circle_grid_areas(cx, cy, r, xs, ys, out.data(), sc);
}

void circle_grid_areas(double cx, double cy, double r, std::span<const double> xs,
                       std::span<const double> ys, double* out, GridAreaScratch& sc) {
    const size_t nx = xs.size() - 1, ny = ys.size() - 1;
    // Per column line: x (relative, clamped) and g(x). Per row line: y, its chord half-width
    // xc and g(-xc), g(xc). G(x, y) is then arithmetic only (see G above).
    auto& X = sc.X;
    auto& gX = sc.gX;
    auto& Y = sc.Y;
    auto& XC = sc.XC;
    auto& gm = sc.gm;
    auto& gp = sc.gp;
    X.resize(nx + 1);
    gX.resize(nx + 1);
    Y.resize(ny + 1);
    XC.resize(ny + 1);
    gm.resize(ny + 1);
    gp.resize(ny + 1);
    // asin is most of the cost: lines outside the disc need none (g is 0 or the half-disc),
    // and g(x) + g(-x) is the half-disc, so each chord needs one.
    const double half_disc = 0.5 * M_PI * r * r;
    for (size_t k = 0; k <= nx; ++k) {
        X[k] = std::clamp(xs[k] - cx, -r, r);
        gX[k] = X[k] <= -r ? 0.0 : X[k] >= r ? half_disc : g(X[k], r);
    }
    for (size_t l = 0; l <= ny; ++l) {
        Y[l] = ys[l] - cy;
        double a = std::fabs(Y[l]);
        XC[l] = a >= r ? 0.0 : std::sqrt(r * r - a * a);
        gm[l] = a >= r ? 0.5 * half_disc : g(-XC[l], r);
        gp[l] = half_disc - gm[l];
    }
    auto Gt = [&](size_t k, size_t l) {
        double x = X[k], y = Y[l], s = y >= 0 ? 1.0 : -1.0;
        if (std::fabs(y) >= r)
            return s * gX[k];
        double xc = XC[l];
        if (x <= -xc)
            return s * gX[k];
        if (x <= xc)
            return s * gm[l] + y * (x + xc);
        return s * gm[l] + y * 2.0 * xc + s * (gX[k] - gp[l]);
    };
    // G at every grid corner once (each is shared by up to four cells), then per cell the
    // same difference of the four as circle_rectangle_area takes.
    auto& corner = sc.corner;
    corner.resize((nx + 1) * (ny + 1));
    for (size_t l = 0; l <= ny; ++l)
        for (size_t k = 0; k <= nx; ++k)
            corner[l * (nx + 1) + k] = Gt(k, l);
    for (size_t j = 0; j < ny; ++j) {
        const double* lo = corner.data() + j * (nx + 1);
        const double* hi = lo + (nx + 1);
        for (size_t i = 0; i < nx; ++i) {
            double a = (hi[i + 1] - hi[i]) - (lo[i + 1] - lo[i]);
            out[j * nx + i] = std::max(0.0, a);
        }
    }
}

} // namespace mush::coupler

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

} // namespace mush::coupler

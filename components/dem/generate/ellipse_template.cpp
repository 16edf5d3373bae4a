#include "generate/ellipse_template.hpp"

#include "common/error.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <gsl/gsl_errno.h>
#include <gsl/gsl_roots.h>
#include <numbers>
#include <sstream>

namespace mush::dem {

namespace {
struct FitProblem {
    double a, area;
};
double union_minus_area(double r, void* p) {
    const auto* f = static_cast<FitProblem*>(p);
    const double c = f->a - r;
    return union_moments({{{-c, 0}, r}, {{c, 0}, r}}).area - f->area;
}
// Area of the symmetric difference of the ellipse and the two circles, by strips along x.
double symmetric_difference(double a, double b, double r, double c) {
    const int n = 4000;
    double sum = 0;
    for (int k = 0; k < n; ++k) {
        const double x = -a + (k + 0.5) * 2 * a / n;
        const double he = b * std::sqrt(std::max(0.0, 1 - x * x / (a * a)));
        double hc = 0;
        for (double cx : {-c, c}) {
            const double dx = x - cx;
            if (std::fabs(dx) < r)
                hc = std::max(hc, std::sqrt(r * r - dx * dx));
        }
        sum += 2 * std::fabs(he - hc);
    }
    return sum * 2 * a / n;
}
} // namespace

std::vector<CircleShape> TwoCircleTemplate::circles(const Vec2& center, double angle) const {
    const Vec2 u{std::cos(angle), std::sin(angle)};
    if (half_separation <= 1e-12 * radius)
        return {{center, radius}};
    return {{center - half_separation * u, radius}, {center + half_separation * u, radius}};
}

TwoCircleTemplate fit_two_circles(const Ellipse& e) {
    const double a = 0.5 * std::max(e.major, e.minor), b = 0.5 * std::min(e.major, e.minor);
    if (!(b > 0))
        throw InputError("ellipse axes must be > 0 m, got " + std::to_string(e.major) + ", " +
                         std::to_string(e.minor));
    TwoCircleTemplate t;
    t.ellipse_area = std::numbers::pi * a * b;
    if (a - b <= 1e-9 * a) {
        t.radius = a;
        t.half_separation = 0;
    } else {
        // r in (b, a): at r = a the union is the disk pi a^2 (> area), at r -> a/2 two touching
        // disks of area pi a^2 / 2 (< area when b < a/2 fails); bracket from below by the
        // smallest r whose union still exceeds nothing: search [a/2, a].
        FitProblem fp{a, t.ellipse_area};
        gsl_function F{&union_minus_area, &fp};
        double lo = 0.5 * a, hi = a;
        if (union_minus_area(lo, &fp) > 0) {
            // Very elongated ellipse (b < ~a/2): two touching circles already exceed the
            // area; keep them touching.
            t.radius = lo;
        } else {
            gsl_root_fsolver* s = gsl_root_fsolver_alloc(gsl_root_fsolver_brent);
            gsl_root_fsolver_set(s, &F, lo, hi);
            for (int it = 0; it < 100; ++it) {
                gsl_root_fsolver_iterate(s);
                lo = gsl_root_fsolver_x_lower(s);
                hi = gsl_root_fsolver_x_upper(s);
                if (gsl_root_test_interval(lo, hi, 0, 1e-13) == GSL_SUCCESS)
                    break;
            }
            t.radius = gsl_root_fsolver_root(s);
            gsl_root_fsolver_free(s);
        }
        t.half_separation = a - t.radius;
    }
    const double c = t.half_separation;
    t.union_area = union_moments(t.circles({0, 0}, 0)).area;
    t.shape_error = symmetric_difference(a, b, t.radius, c) / t.ellipse_area;
    return t;
}

std::vector<Ellipse> read_ellipse_csv(const std::string& path) {
    std::ifstream in(path);
    if (!in)
        throw InputError("cannot read grain ellipse file '" + path + "'");
    std::vector<Ellipse> out;
    std::string line;
    int row = 0;
    while (std::getline(in, line)) {
        ++row;
        if (line.empty() || line[0] == '#')
            continue;
        std::replace(line.begin(), line.end(), ',', ' ');
        std::istringstream is(line);
        double M, m;
        if (!(is >> M >> m)) {
            if (row == 1)
                continue; // header
            throw InputError(path + ":" + std::to_string(row) +
                             ": expected 'major,minor' in m, got '" + line + "'");
        }
        if (!(M > 0 && m > 0 && M < 1 && m < 1))
            throw InputError(path + ":" + std::to_string(row) +
                             ": axes must be in (0, 1) m, got '" + line + "'");
        out.push_back({M, m});
    }
    if (out.empty())
        throw InputError("grain ellipse file '" + path + "' has no rows");
    return out;
}

std::vector<Ellipse> group_into_templates(std::vector<Ellipse> g, int n) {
    if (n <= 0 || size_t(n) > g.size())
        throw InputError("number of templates must be in [1, " + std::to_string(g.size()) + "]");
    std::sort(g.begin(), g.end(), [](const Ellipse& x, const Ellipse& y) {
        return x.major * x.minor < y.major * y.minor;
    });
    std::vector<Ellipse> out;
    for (int k = 0; k < n; ++k) {
        const size_t b = g.size() * size_t(k) / size_t(n), e = g.size() * size_t(k + 1) / size_t(n);
        Ellipse m{0, 0};
        for (size_t i = b; i < e; ++i) {
            m.major += g[i].major / double(e - b);
            m.minor += g[i].minor / double(e - b);
        }
        out.push_back(m);
    }
    return out;
}

} // namespace mush::dem

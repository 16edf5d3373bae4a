// dem.clump_mass: area and polar moment of two-circle clumps (the lens counted once) against an
// independent integral: along x, the vertical section of the union is the union of two chords,
// whose length and moments are integrated with GSL's adaptive quadrature.
#include "body/clump_geometry.hpp"
#include "simulation.hpp"
#include "validation/cases.hpp"

#include <algorithm>
#include <cmath>
#include <gsl/gsl_errno.h>
#include <gsl/gsl_integration.h>
#include <random>

namespace mush::dem::cases {

using mush::validation::CaseResult;
using mush::validation::Metric;

namespace {
struct Section {
    double length = 0, first_y = 0, second_y = 0;
};
// Union of the chords of two circles (centres on any line) at abscissa x.
Section section(const std::vector<CircleShape>& cs, double x) {
    std::vector<std::pair<double, double>> iv;
    for (const auto& c : cs) {
        const double dx = x - c.center.x();
        if (std::fabs(dx) < c.radius) {
            const double h = std::sqrt(c.radius * c.radius - dx * dx);
            iv.push_back({c.center.y() - h, c.center.y() + h});
        }
    }
    std::sort(iv.begin(), iv.end());
    Section s;
    double lo = 0, hi = 0;
    bool open = false;
    auto close = [&] {
        s.length += hi - lo;
        s.first_y += 0.5 * (hi * hi - lo * lo);
        s.second_y += (hi * hi * hi - lo * lo * lo) / 3;
    };
    for (const auto& [a, b] : iv) {
        if (open && a <= hi) {
            hi = std::max(hi, b);
        } else {
            if (open)
                close();
            lo = a;
            hi = b;
            open = true;
        }
    }
    if (open)
        close();
    return s;
}

struct Integrand {
    const std::vector<CircleShape>* cs;
    int which; // 0 area, 1 x-moment, 2 y-moment, 3 second moment about origin
};

double f(double x, void* p) {
    auto* in = static_cast<Integrand*>(p);
    const Section s = section(*in->cs, x);
    switch (in->which) {
    case 0: return s.length;
    case 1: return x * s.length;
    case 2: return s.first_y;
    default: return x * x * s.length + s.second_y;
    }
}

double integrate(const std::vector<CircleShape>& cs, int which) {
    double lo = 1e300, hi = -1e300;
    std::vector<double> breaks;
    for (const auto& c : cs) {
        lo = std::min(lo, c.center.x() - c.radius);
        hi = std::max(hi, c.center.x() + c.radius);
        breaks.push_back(c.center.x() - c.radius);
        breaks.push_back(c.center.x() + c.radius);
    }
    gsl_set_error_handler_off(); // a roundoff warning still leaves a result far below 1e-4
    Integrand in{&cs, which};
    gsl_function F{&f, &in};
    gsl_integration_workspace* w = gsl_integration_workspace_alloc(2000);
    std::sort(breaks.begin(), breaks.end());
    double sum = 0;
    for (size_t k = 0; k + 1 < breaks.size(); ++k) {
        if (breaks[k + 1] <= breaks[k])
            continue;
        double r = 0, err = 0;
        // Chord intersections make the integrand kinked: QAGS handles the endpoint sqrt.
        gsl_integration_qags(&F, breaks[k], breaks[k + 1], 0, 1e-10, 2000, w, &r, &err);
        sum += r;
    }
    gsl_integration_workspace_free(w);
    (void)lo;
    (void)hi;
    return sum;
}
} // namespace

mush::validation::Case clump_mass() {
    return {"dem.clump_mass", "mass and inertia of two-circle clumps vs exact integrals", [] {
                std::mt19937_64 rng(7);
                std::uniform_real_distribution<double> U(0, 1);
                double worst_m = 0, worst_i = 0, worst_c = 0;
                const double rho = 2620, t = 1.0;
                int n = 0;
                for (int k = 0; k < 200; ++k) {
                    const double r1 = 30e-6 + 40e-6 * U(rng), r2 = 30e-6 + 40e-6 * U(rng);
                    // Separations from nested to just touching, at a random orientation.
                    const double D = (r1 + r2) * U(rng);
                    const double ang = 2 * 3.141592653589793 * U(rng);
                    const Vec2 c1{1e-4 * U(rng), 1e-4 * U(rng)};
                    std::vector<CircleShape> cs{{c1, r1},
                                                {c1 + D * Vec2(std::cos(ang), std::sin(ang)), r2}};
                    Parameters p;
                    p.thickness = t;
                    Simulation sim(p);
                    sim.add_body(cs, rho);
                    const double A = integrate(cs, 0);
                    const Vec2 cen{integrate(cs, 1) / A, integrate(cs, 2) / A};
                    const double J = integrate(cs, 3) - A * cen.squaredNorm();
                    const double m_ref = rho * t * A, I_ref = rho * t * J;
                    worst_m = std::max(worst_m, std::fabs(sim.bodies().mass[0] / m_ref - 1));
                    worst_i = std::max(worst_i, std::fabs(sim.bodies().inertia[0] / I_ref - 1));
                    worst_c = std::max(worst_c, (sim.bodies().position[0] - cen).norm() /
                                                    std::max(r1, r2));
                    ++n;
                }
                CaseResult res;
                res.metrics.push_back(Metric::at_most("max rel. error mass", worst_m, 1e-4));
                res.metrics.push_back(Metric::at_most("max rel. error inertia", worst_i, 1e-4));
                res.metrics.push_back(
                    Metric::at_most("max centroid error / radius", worst_c, 1e-4));
                res.notes.push_back(std::to_string(n) +
                                    " random clumps, radii 30-70 um, separations 0 to r1 + r2");
                return res;
            }};
}

} // namespace mush::dem::cases

// dem.critical_state: a dense and a loose pack of ~800 two-circle grains, sheared biaxially
// (top and bottom walls at a constant strain rate, side walls servo-held at the confining
// stress) to 50% axial strain. Both must reach the same stress ratio M = q/p' and void ratio
// (averaged over 30-50% strain; e of the whole sample, area between the walls over solid area
// minus overlaps; a central measurement circle's e is reported too) within 5%.
// Conventions: 2D stresses from the walls (N/m), p' = (s1 + s2)/2, q = (s1 - s2)/2, so
// M = q/p' = sin(phi_mob); the full deviator s1 - s2 gives twice that (reported too).
// dem.critical_state.paper_friction: the dense pack sheared with the paper's Table 3 friction,
// M against the paper's 0.428 (which is M with the deviator s1 - s2).
#include "generate/sample.hpp"
#include "measure/measurement_circle.hpp"
#include "validation/cases.hpp"
#include "walls/servo.hpp"

#include <algorithm>
#include <cmath>
#include <string>

namespace mush::dem::cases {

using mush::validation::CaseResult;
using mush::validation::Metric;

namespace {
struct CriticalState {
    double M = 0, e = 0, e0 = 0, peak_M = 0, e_circle = 0;
    int grains = 0;
};

double solid_area(const Simulation& sim) {
    // Union area of every clump minus the lens of every touching circle pair.
    double a = 0;
    const auto& B = sim.bodies();
    const auto& C = sim.circles();
    for (size_t b = 0; b < B.size(); ++b) {
        std::vector<CircleShape> shape;
        for (int32_t c = B.circle_begin[b]; c < B.circle_begin[b + 1]; ++c)
            shape.push_back({C.offset[size_t(c)], C.radius[size_t(c)]});
        a += union_moments(shape).area;
    }
    for (const auto& c : sim.contacts())
        if (c.circle_i >= 0 && c.overlap > 0)
            a -= lens_moments({C.position[size_t(c.circle_i)], C.radius[size_t(c.circle_i)]},
                              {C.position[size_t(c.circle_j)], C.radius[size_t(c.circle_j)]})
                     .area;
    return a;
}

// Shearing contact friction: the generic granular set (sliding 0.5, rolling 0.1) or the paper's
// Table 3 (sliding 0.05: the liquid lubricates; rolling 0.5).
struct ShearFriction {
    double sliding = 0.5, rolling = 0.1;
};

CriticalState shear(double friction_generation, double rolling_generation,
                    ShearFriction shearing = {}) {
    SampleSpec s;
    s.width = s.height = 10e-3;
    s.mean_diameter = 120e-6;
    s.min_diameter = 90e-6;
    s.max_diameter = 160e-6;
    s.density = 2625;
    s.target_packing = 0.85;
    s.scale = 0.33;
    s.friction_generation = friction_generation;
    s.rolling_generation = rolling_generation;
    s.max_steps = 30000;
    s.seed = 5;
    GenerationReport rep;
    Simulation sim = compress_sample(s, rep);
    // Shearing: same stiffness as the generation, the chosen friction.
    Parameters p = sim.parameters();
    p.contact.friction = shearing.sliding;
    p.contact.rolling = shearing.rolling;
    p.contact.wall_friction = 0;
    sim.set_parameters(p);
    auto& W = sim.walls();
    const double H0 = (W[2].center() - W[0].center()).y();
    const double rate = 0.6; // 1/s axial strain rate: inertial number ~ 1e-2
    const double W0 = (W[1].center() - W[3].center()).x();
    for (int k : {0, 2}) {
        // Platens long enough for the sample to widen to 3x without grains passing their ends.
        const Vec2 mid = W[size_t(k)].center(), u = (W[size_t(k)].b - W[size_t(k)].a).normalized();
        W[size_t(k)].a = mid - 2.5 * W0 * u;
        W[size_t(k)].b = mid + 2.5 * W0 * u;
        W[size_t(k)].mode = WallMode::Prescribed;
        W[size_t(k)].velocity = 0.5 * rate * H0 * W[size_t(k)].inward_normal;
    }
    const double solid0 = solid_area(sim);
    auto box_area = [&] {
        return (W[1].center() - W[3].center()).x() * (W[2].center() - W[0].center()).y();
    };
    CriticalState cs;
    cs.grains = int(sim.bodies().size());
    cs.e0 = box_area() / solid0 - 1;
    double sumM = 0, sume = 0;
    int n = 0;
    while (true) {
        sim.advance(500);
        const double strain = 1 - (W[2].center() - W[0].center()).y() / H0;
        const double s1 = 0.5 * (measured_stress(W[0], W) + measured_stress(W[2], W));
        const double s3 = 0.5 * (measured_stress(W[1], W) + measured_stress(W[3], W));
        const double M = (s1 - s3) / (s1 + s3);
        cs.peak_M = std::max(cs.peak_M, M);
        if (strain > 0.30) {
            sumM += M;
            // Void ratio where the shear bands cross: a measurement circle at the centre of the
            // sample (0.3 of its width), whose packing fraction is exact (cut circles, overlaps).
            const Measurer meas(sim);
            const Vec2 centre{0.5 * (W[1].center().x() + W[3].center().x()),
                              0.5 * (W[0].center().y() + W[2].center().y())};
            const double R = 0.35 * std::min((W[1].center() - W[3].center()).x(),
                                             (W[2].center() - W[0].center()).y());
            cs.e_circle += meas.measure(centre, R).void_ratio;
            sume += box_area() / solid_area(sim) - 1;
            ++n;
        }
        if (strain >= 0.50)
            break;
    }
    cs.M = sumM / n;
    cs.e = sume / n;
    cs.e_circle /= n;
    return cs;
}
} // namespace

mush::validation::Case critical_state() {
    return {"dem.critical_state",
            "dense and loose packs sheared biaxially reach one stress ratio and void ratio",
            [] {
                const CriticalState dense = shear(0.0, 0.0), loose = shear(0.5, 0.0);
                CaseResult res;
                res.metrics.push_back(
                    Metric::within("M loose / M dense", loose.M / dense.M, 1.0, 0.05));
                res.metrics.push_back(
                    Metric::within("e loose / e dense", loose.e / dense.e, 1.0, 0.05));
                res.metrics.push_back(Metric::at_least("e0 loose - e0 dense (packs differ)",
                                                       loose.e0 - dense.e0, 0.01));
                char line[600];
                std::snprintf(line, sizeof line,
                              "dense: %d grains, e0 %.4f, peak M %.4f, critical M %.4f, e %.4f "
                              "(central circle %.4f); loose: e0 %.4f, peak M %.4f, critical M %.4f, "
                              "e %.4f (central circle %.4f)",
                              dense.grains, dense.e0, dense.peak_M, dense.M, dense.e, dense.e_circle,
                              loose.e0, loose.peak_M, loose.M, loose.e, loose.e_circle);
                res.notes.push_back(line);
                std::snprintf(line, sizeof line,
                              "M = q/p' with q = (s1 - s2)/2 (= sin phi); with q = s1 - s2 it is "
                              "%.4f. These contacts slide at friction 0.5; the paper's (0.05) "
                              "are in dem.critical_state.paper_friction.",
                              2 * 0.5 * (dense.M + loose.M));
                res.notes.push_back(line);
                return res;
            }};
}

mush::validation::Case critical_state_paper_friction() {
    // Which q does the paper's q = 0.428 p' use? Its reference [22] is critical-state soil
    // mechanics, where q = s1 - s3; in 2D with p' = (s1 + s2)/2 that is M = 2 sin(phi). The
    // paper's Table 3 contacts (sliding 0.05, rolling 0.5) sheared to the critical state answer
    // it: their M in either convention, against 0.428.
    return {"dem.critical_state.paper_friction",
            "the paper's Table 3 contact friction sheared biaxially to the critical state: M in "
            "both conventions against the paper's 0.428",
            [] {
                const CriticalState cs = shear(0.0, 0.0, ShearFriction{0.05, 0.5});
                CaseResult res;
                res.metrics.push_back(Metric::within("M with q = s1 - s2 (2 sin phi) / 0.428",
                                                     2 * cs.M / 0.428, 1.0, 0.25));
                char line[400];
                std::snprintf(line, sizeof line,
                              "%d grains, sliding friction 0.05, rolling 0.5: e0 %.4f, peak M "
                              "%.4f, critical M (q = (s1 - s2)/2, sin phi) %.4f, with "
                              "q = s1 - s2 %.4f (phi = %.1f deg), e %.4f (central circle %.4f)",
                              cs.grains, cs.e0, cs.peak_M, cs.M, 2 * cs.M,
                              std::asin(std::min(1.0, cs.M)) * 180 / M_PI, cs.e, cs.e_circle);
                res.notes.push_back(line);
                return res;
            }};
}

} // namespace mush::dem::cases

// Generation with a grain-size gradient across the sample (sample.size_gradient): the grains on
// the right are larger than those on the left by the factor the option asks for, the mean size
// and the packing fraction stay those of the uniform sample, and g = 0 is the uniform sample
// itself (the same draws, the same pack).
#include "generate/sample.hpp"

#include <catch2/catch.hpp>
#include <cmath>
#include <iomanip>

using namespace mush::dem;

namespace {

struct ThirdsSizes {
    double left = 0, right = 0; // m, mean equivalent diameter sqrt(4 m / (pi rho t)) per third
    int grains = 0;
    double solid_area = 0;      // m^2
};

ThirdsSizes sizes_by_third(const Simulation& sim, double density, double thickness) {
    const auto& B = sim.bodies();
    double x_min = 1e300, x_max = -1e300;
    for (size_t b = 0; b < B.size(); ++b) {
        x_min = std::min(x_min, B.position[b].x());
        x_max = std::max(x_max, B.position[b].x());
    }
    double sum[2] = {0, 0}, area = 0;
    int n[2] = {0, 0};
    for (size_t b = 0; b < B.size(); ++b) {
        area += B.mass[b] / (density * thickness);
        const double u = (B.position[b].x() - x_min) / (x_max - x_min);
        const int k = u < 1.0 / 3 ? 0 : u > 2.0 / 3 ? 1 : -1;
        if (k < 0)
            continue;
        sum[k] += std::sqrt(4 * B.mass[b] / (M_PI * density * thickness));
        ++n[k];
    }
    return {sum[0] / n[0], sum[1] / n[1], int(B.size()), area};
}

SampleSpec small_spec(double g) {
    SampleSpec s;
    s.scale = 0.3;
    s.size_gradient = g;
    s.measurement_circles = 0;
    return s;
}

} // namespace

TEST_CASE("a size gradient makes the right third's grains larger, at the same packing") {
    const double g = 0.6;
    GenerationReport rep_g, rep_0;
    const auto spec_g = small_spec(g), spec_0 = small_spec(0);
    const Simulation graded = compress_sample(spec_g, rep_g);
    const Simulation uniform = compress_sample(spec_0, rep_0);
    const auto sg = sizes_by_third(graded, spec_g.density, spec_g.shear.thickness);
    const auto s0 = sizes_by_third(uniform, spec_0.density, spec_0.shear.thickness);
    REQUIRE(rep_g.settled);
    REQUIRE(rep_0.settled);
    INFO("graded: " << sg.grains << " grains, " << sg.solid_area << " m^2, " << rep_g.steps
                    << " steps, box " << rep_g.box_width << " x " << rep_g.box_height
                    << " m; uniform: " << s0.grains << " grains, " << s0.solid_area << " m^2, "
                    << rep_0.steps << " steps, box " << rep_0.box_width << " x "
                    << rep_0.box_height << " m");
    // Grains are placed with a number density ~ 1/f^2, f = 1 + g (u - 1/2), and compression
    // keeps their order across the box: the mean f over [a, b] is
    // ln(f(b)/f(a)) / (1/f(a) - 1/f(b)), 0.792 and 1.194 for the outer thirds at g = 0.6.
    auto f = [&](double u) { return 1 + g * (u - 0.5); };
    auto mean_f = [&](double a, double b) {
        return std::log(f(b) / f(a)) / (1 / f(a) - 1 / f(b));
    };
    const double expected = mean_f(2.0 / 3, 1) / mean_f(0, 1.0 / 3);
    CHECK(sg.right / sg.left == Approx(expected).epsilon(0.12));
    CHECK(s0.right / s0.left == Approx(1).epsilon(0.06));
    // The grain count is set from the mean grain area, (1 - g^2/4) of the uniform's: the same
    // solid area in a box of the same size.
    CHECK(sg.solid_area == Approx(s0.solid_area).epsilon(0.03));
    CHECK(rep_g.box_width * rep_g.box_height ==
          Approx(rep_0.box_width * rep_0.box_height).epsilon(0.05));
}

TEST_CASE("size_gradient = 0 draws the packs of the code before the option") {
    // The option draws nothing when it is off. The figures below are this spec's pack after 200
    // compression steps (seed 1) as this code makes it; dem.generation.C made the same pack as
    // before the option (session 10's CI: packing 0.897468, F_0 1.52e-8 N, 22800 steps, as
    // session 9's). A change of the draws moves the grains by their size; the tolerance only
    // allows for rounding.
    SampleSpec plain;
    plain.scale = 0.1;
    plain.initial_packing = 0.35;
    plain.measurement_circles = 0;
    plain.max_steps = 200;
    GenerationReport rep;
    const Simulation a = compress_sample(plain, rep);
    const auto& B = a.bodies();
    INFO(std::setprecision(17) << "grains " << B.size() << ", body 0 at " << B.position[0].x()
                               << ", " << B.position[0].y() << ", body 7 at "
                               << B.position[7].x() << ", " << B.position[7].y());
    CHECK(B.size() == 51u);
    CHECK(B.position[0].x() == Approx(0.00033334991646788659).epsilon(1e-9));
    CHECK(B.position[0].y() == Approx(0.00014933576547762186).epsilon(1e-9));
    CHECK(B.position[7].x() == Approx(0.00087172435776730389).epsilon(1e-9));
}

TEST_CASE("a size gradient of 2 or more is refused, naming the key") {
    SampleSpec s = small_spec(2.0);
    GenerationReport rep;
    REQUIRE_THROWS_WITH(compress_sample(s, rep), Catch::Contains("sample.size_gradient"));
}

// Measurement circles: packing fraction of a known arrangement and Love-Weber stress of a
// compressed lattice against the wall stress.
#include "measure/measurement_circle.hpp"
#include "generate/ellipse_template.hpp"

#include <catch2/catch.hpp>
#include <cmath>
#include <numbers>

using namespace mush::dem;

TEST_CASE("packing fraction of a square lattice of disks is pi/4") {
    Parameters p;
    Simulation sim(p);
    const double r = 1e-4;
    for (int i = 0; i < 40; ++i)
        for (int j = 0; j < 40; ++j)
            sim.add_body({{{(2 * i + 1) * r, (2 * j + 1) * r}, r * (1 - 1e-9)}}, 1000);
    sim.advance(1);
    Measurer m(sim);
    // A large circle over the centre: the cut disks' areas are exact, so only the lattice's own
    // fluctuation about pi/4 inside a circle remains (small for R = 15 spacings).
    const auto res = m.measure({40 * r, 40 * r}, 30 * r);
    CHECK(res.packing_fraction == Approx(std::numbers::pi / 4).epsilon(5e-3));
    CHECK(res.void_ratio == Approx((1 - res.packing_fraction) / res.packing_fraction));
}

TEST_CASE("a bonded pair that touches loses its lens once") {
    // Two disks overlapping by a fifth of a radius and bonded: contacts() lists the pair twice,
    // as a contact and as its bond; the packing fraction takes the lens out once.
    Parameters p;
    Simulation sim(p);
    const double r = 1e-4, d = 1.8 * r;
    sim.add_body({{{0, 0}, r}}, 1000);
    sim.add_body({{{d, 0}, r}}, 1000);
    sim.add_bond(0, 1);
    sim.advance(1);
    int listed = 0;
    for (const auto& c : sim.contacts())
        listed += (c.circle_i >= 0 && c.overlap > 0);
    REQUIRE(listed == 2); // the contact and the bond
    const double dist = (sim.circles().position[1] - sim.circles().position[0]).norm();
    // the lens of two equal circles at distance D: 2 r^2 acos(D / 2r) - (D / 2) sqrt(4r^2 - D^2)
    const double lens =
        2 * r * r * std::acos(dist / (2 * r)) - 0.5 * dist * std::sqrt(4 * r * r - dist * dist);
    const double R = 10 * r;
    const auto res = Measurer(sim).measure({0.5 * d, 0}, R);
    CHECK(res.packing_fraction ==
          Approx((2 * std::numbers::pi * r * r - lens) / (std::numbers::pi * R * R)).epsilon(1e-9));
}

TEST_CASE("ellipse to two circles: area kept, tips kept, shape error small") {
    const auto t = fit_two_circles({150e-6, 100e-6});
    CHECK(t.union_area == Approx(t.ellipse_area).epsilon(1e-10));
    CHECK(t.radius + t.half_separation == Approx(75e-6).epsilon(1e-12));
    CHECK(t.shape_error < 0.1);
    const auto round = fit_two_circles({100e-6, 100e-6});
    CHECK(round.half_separation == 0);
    CHECK(round.shape_error < 1e-3);
}

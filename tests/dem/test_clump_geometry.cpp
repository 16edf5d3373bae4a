// Union moments of circles: closed forms for one disk, two disjoint disks, a nested disk and two
// equal disks with a known lens; refusal of triple overlaps.
#include "body/clump_geometry.hpp"
#include "common/error.hpp"

#include <catch2/catch.hpp>
#include <cmath>
#include <numbers>

using namespace mush::dem;
constexpr double pi = std::numbers::pi;

TEST_CASE("one disk: area pi r^2, polar moment pi r^4 / 2") {
    const auto m = union_moments({{{1, 2}, 0.5}});
    CHECK(m.area == Approx(pi * 0.25).epsilon(1e-14));
    CHECK(m.centroid.x() == Approx(1));
    CHECK(m.polar_about_centroid == Approx(pi * std::pow(0.5, 4) / 2).epsilon(1e-14));
}

TEST_CASE("two disjoint disks: parallel axis theorem") {
    const auto m = union_moments({{{-1, 0}, 0.5}, {{1, 0}, 0.5}});
    const double a = pi * 0.25;
    CHECK(m.area == Approx(2 * a));
    CHECK(m.polar_about_centroid == Approx(2 * (a * 0.125 + a * 1.0)));
}

TEST_CASE("a disk inside another counts once") {
    const auto m = union_moments({{{0, 0}, 1.0}, {{0.2, 0}, 0.3}});
    CHECK(m.area == Approx(pi).epsilon(1e-14));
    CHECK(m.centroid.norm() == Approx(0).margin(1e-14));
    CHECK(m.polar_about_centroid == Approx(pi / 2).epsilon(1e-14));
}

TEST_CASE("two equal disks at distance r: lens area (2 pi / 3 - sqrt(3) / 2) r^2") {
    const double r = 1.0;
    const auto lens = lens_moments({{0, 0}, r}, {{r, 0}, r});
    CHECK(lens.area == Approx((2 * pi / 3 - std::sqrt(3.0) / 2) * r * r).epsilon(1e-13));
    CHECK(lens.centroid.x() == Approx(0.5 * r));
    const auto u = union_moments({{{0, 0}, r}, {{r, 0}, r}});
    CHECK(u.area == Approx(2 * pi * r * r - lens.area).epsilon(1e-13));
    CHECK(u.centroid.x() == Approx(0.5 * r));
}

TEST_CASE("three circles sharing a region are refused") {
    CHECK_THROWS_AS(union_moments({{{0, 0}, 1}, {{1, 0}, 1}, {{0.5, 0.5}, 1}}), mush::InputError);
    CHECK_NOTHROW(union_moments({{{0, 0}, 1}, {{1.5, 0}, 1}, {{3, 0}, 1}}));
}

// The peak-and-softening criterion of Fig. 13a (components/analysis/paper/plate_softening.hpp)
// on curves whose answer is known: a peak that softens, a rise without a peak, a start-up spike
// in the first diameter, a late dip of a single window, and a travel too short to judge.
#include "paper/plate_softening.hpp"

#include <catch2/catch.hpp>
#include <cmath>
#include <random>
#include <vector>

using mush::analysis::paper::plate_softening;

namespace {
struct Curve {
    std::vector<double> d, s;
};
// Sampled every 0.01 d from 0 to `travel` d.
template <class F>
Curve sample(double travel, F stress) {
    Curve c;
    for (int i = 0; i * 0.01 <= travel + 1e-9; ++i) {
        c.d.push_back(i * 0.01);
        c.s.push_back(stress(i * 0.01));
    }
    return c;
}
} // namespace

TEST_CASE("a curve that peaks at 2 d and falls by 30% softens") {
    // 1e-4 N/m rising linearly to 2e-4 at 2 d, then falling linearly to 1.4e-4 at 10 d.
    const auto c =
        sample(10, [](double d) { return d < 2 ? 1e-4 * (1 + d / 2) : 2e-4 - 7.5e-6 * (d - 2); });
    const auto r = plate_softening(c.d, c.s);
    REQUIRE(r);
    CHECK(r->softens);
    // The running mean of an uneven tent peaks where the window's two ends read the same:
    // 5e-5 (2.25 - x) = 7.5e-6 (x - 1.75), x = 2.185 d, toward the gentler side; 1.984e-4 N/m.
    CHECK(r->peak_at_d == Approx(2.185).margin(0.011));
    CHECK(r->peak_N_m == Approx(1.9837e-4).epsilon(1e-3));
    CHECK(r->last_d_mean_N_m == Approx(2e-4 - 7.5e-6 * 7.5).epsilon(1e-3)); // mean over 9-10 d
    CHECK(r->travel_d == Approx(10));
}

TEST_CASE("a rising curve has no peak, and a start-up spike in the first diameter is skipped") {
    // A spike of 5e-4 N/m at 0.1 d, then a steady rise from 1e-4 to 2e-4 N/m at 8 d.
    const auto c =
        sample(8, [](double d) { return std::abs(d - 0.1) < 0.02 ? 5e-4 : 1e-4 * (1 + d / 8); });
    const auto r = plate_softening(c.d, c.s);
    REQUIRE(r);
    CHECK_FALSE(r->softens);
    CHECK(r->peak_at_d > 7.5); // the end of the rise, not the spike
}

TEST_CASE("a plateau with one low window at the end does not soften") {
    // Flat at 2e-4 N/m; the last 0.2 d read 25% low: the last diameter's mean is 5% low, not 10.
    const auto c = sample(6, [](double d) { return d > 5.8 ? 1.5e-4 : 2e-4; });
    const auto r = plate_softening(c.d, c.s);
    REQUIRE(r);
    CHECK(r->last_d_mean_N_m == Approx(0.95 * 2e-4).epsilon(0.01));
    CHECK_FALSE(r->softens);
}

TEST_CASE(
    "a peak in the last quarter of the travel is not a softening, and short runs are not judged") {
    const auto late =
        sample(8, [](double d) { return d < 6.5 ? 1e-4 * d : 6.5e-4 - 2e-4 * (d - 6.5); });
    const auto r = plate_softening(late.d, late.s);
    REQUIRE(r);
    CHECK(r->peak_at_d > 6);
    CHECK_FALSE(r->softens);
    const auto short_run = sample(1.5, [](double) { return 1e-4; });
    CHECK_FALSE(plate_softening(short_run.d, short_run.s));
    const std::vector<double> d{0, 1, 2, 3}, s{1, 2, 3};
    CHECK_THROWS(plate_softening(d, s));
}

TEST_CASE("a start-up transient that decays through the first diameter is not a peak") {
    // The plate engages over 0.05 d, then the stress decays from 1.4e-4 towards 1e-4 N/m:
    // 1e-4 (1 + 0.4 exp(-u / 2)). From 1 d on its running mean is highest at 1 d, the edge of
    // the skipped start, and the last diameter is 0.81 of it: the search's maximum is the
    // window's edge of a falling curve, which the criterion once called a peak that softens.
    const auto c = sample(8, [](double d) {
        const double s = 1e-4 * (1 + 0.4 * std::exp(-d / 2));
        return d < 0.05 ? s * d / 0.05 : s;
    });
    const auto r = plate_softening(c.d, c.s);
    REQUIRE(r);
    CHECK(r->peak_at_d == Approx(1.0).margin(0.011));
    CHECK(r->last_d_mean_N_m < 0.9 * r->peak_N_m);
    CHECK(r->peak_in_startup);
    CHECK_FALSE(r->softens);
    // With noise the search's maximum falls a little after 1 d on a bump; it is still the
    // start's edge. AR(1) noise of 4.1% with a correlation length of 0.25 d (C's late plate
    // stress at scale 1), 200 draws: the half-window rule flags 87% of them in a Python model
    // of it (a check of the first sample past 1 d alone flagged 64%), so at least 80% here.
    int flagged = 0, softened = 0;
    const int draws = 200;
    for (int seed = 1; seed <= draws; ++seed) {
        std::mt19937 rng{unsigned(seed)};
        std::uniform_real_distribution<double> U(-1, 1);
        const double a = std::exp(-0.01 / 0.25);
        double e = 0;
        const auto noisy = sample(8, [&](double d) {
            e = a * e + std::sqrt(1 - a * a) * 0.041 * std::sqrt(3.0) * U(rng);
            const double s = 1e-4 * (1 + 0.4 * std::exp(-d / 2)) * (1 + e);
            return d < 0.05 ? s * d / 0.05 : s;
        });
        const auto rn = plate_softening(noisy.d, noisy.s);
        REQUIRE(rn);
        flagged += rn->peak_in_startup;
        softened += rn->softens;
    }
    INFO("flagged " << flagged << ", softening " << softened << " of " << draws);
    CHECK(flagged >= 0.8 * draws);
    CHECK(softened <= 0.2 * draws);
    // A peak inside the searched range is no start-up edge: the tent of the first test case.
    const auto tent =
        sample(10, [](double d) { return d < 2 ? 1e-4 * (1 + d / 2) : 2e-4 - 7.5e-6 * (d - 2); });
    CHECK_FALSE(plate_softening(tent.d, tent.s)->peak_in_startup);
}

TEST_CASE("the noise of a window's mean is read from the bins' second differences, which a "
          "straight rise does not move") {
    // A noiseless linear rise of 1e-5 N/m per d (10% of the level per d): every second
    // difference of the 0.5 d bins is zero.
    const auto rise = sample(10, [](double d) { return 1e-4 + 1e-5 * d; });
    const auto r = plate_softening(rise.d, rise.s);
    REQUIRE(r);
    REQUIRE(r->window_noise_N_m);
    CHECK(*r->window_noise_N_m < 1e-12);
    // The same rise with every 0.5 d bin shifted by an independent N(0, 4e-6) N/m: 18 bins from
    // 1 d, 16 overlapping second differences; the square root of their pooled variance reads
    // 0.974 of the sd on average (a Monte Carlo of 20,000 draws), so over 2000 draws (standard
    // error 0.6%) the estimate's mean is 0.974 x 4e-6 within 3%.
    double sum = 0;
    const int draws = 2000;
    for (int seed = 1; seed <= draws; ++seed) {
        std::mt19937 rng{unsigned(seed)};
        std::normal_distribution<double> N(0, 4e-6);
        std::vector<double> shift(21);
        for (double& x : shift)
            x = N(rng);
        const auto noisy =
            sample(10, [&](double d) { return 1e-4 + 1e-5 * d + shift[size_t(d / 0.5 + 1e-9)]; });
        sum += plate_softening(noisy.d, noisy.s)->window_noise_N_m.value();
    }
    const double mean_noise = sum / draws;
    INFO("mean estimate " << mean_noise);
    CHECK(mean_noise == Approx(0.974 * 4e-6).epsilon(0.03));
    // A gap in the series (no sample over 4-5 d) leaves two bins empty: no second difference
    // spans them, and the straight rise still reads zero.
    Curve gap;
    for (size_t i = 0; i < rise.d.size(); ++i)
        if (rise.d[i] < 4.0 - 1e-9 || rise.d[i] >= 5.0 - 1e-9) {
            gap.d.push_back(rise.d[i]);
            gap.s.push_back(rise.s[i]);
        }
    CHECK(*plate_softening(gap.d, gap.s)->window_noise_N_m < 1e-12);
    // Two bins (a travel of 2.2 d) give no estimate; a window of zero is refused.
    const auto short_rise = sample(2.2, [](double d) { return 1e-4 + 1e-5 * d; });
    CHECK_FALSE(plate_softening(short_rise.d, short_rise.s)->window_noise_N_m);
    CHECK_THROWS(plate_softening(rise.d, rise.s, 0.0));
}

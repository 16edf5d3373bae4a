// The drawn null distributions of a candidate's two tests (diagnose/drop_test.hpp) on designs
// whose answer is known in closed form.
#include "diagnose/drop_test.hpp"

#include "common/error.hpp"

#include <catch2/catch.hpp>
#include <cmath>
#include <gsl/gsl_cdf.h>

using namespace mush::diagnose;

namespace {

// Observables of one pool of `rows` rows, its noise from `dof` degrees of freedom.
Observables one_pool(int rows, double dof, bool centred) {
    Observables m;
    for (int i = 0; i < rows; ++i) {
        m.labels.push_back("row " + std::to_string(i));
        m.values.push_back(0.0);
        m.noise.push_back(1.0);
        m.scale.push_back(1.0);
        m.noise_pool.push_back(0);
        m.noise_dof.push_back(dof);
        m.noise_centred.push_back(centred);
    }
    return m;
}

} // namespace

TEST_CASE("with the noise known the tests are the chi-square and F laws", "[diagnose]") {
    Observables m = one_pool(6, 0.0, false); // dof 0: known
    Eigen::MatrixXd design = Eigen::MatrixXd::Random(6, 2);
    const DropTests tests(m);
    REQUIRE_FALSE(tests.drawn());
    const DropTest t = tests(design, 1, 4.0, 8.0);
    CHECK(t.p_noise == gsl_cdf_chisq_Q(4.0, 1));
    CHECK(t.p_lack_of_fit == gsl_cdf_fdist_Q(4.0 / (8.0 / 4), 1, 4));
}

TEST_CASE("a well-known noise estimate draws the chi-square law", "[diagnose]") {
    // 10^6 degrees of freedom: u is 1 to 0.1%, so a drop onto one column is chi-square of 1.
    const Observables m = one_pool(8, 1e6, false);
    Eigen::MatrixXd design(8, 2);
    design.col(0).setOnes();
    design.col(1) << 1, -2, 0.5, 3, -1, 0, 2, -0.5;
    const DropTests tests(m, 20000);
    REQUIRE(tests.drawn());
    // One binomial standard deviation at p = 0.05 over 20000 draws: 0.0015.
    CHECK(tests(design, 1, 3.841, 6.0).p_noise == Approx(0.05).margin(0.005));
    CHECK(tests(design, 1, 6.635, 6.0).p_noise == Approx(0.01).margin(0.0025));
}

TEST_CASE("a centred pool's rows, each weighted by a deviation's own spread, drop by n / (n - 1) "
          "x chi-square",
          "[diagnose]") {
    // Two rows that are each other's negative (a profile of 2 points less its mean), each
    // scaled by a deviation's sd sigma sqrt(1/2): along (1, -1) / sqrt(2) the weighted noise has
    // variance 2, so a drop of delta is chi-square of 1 at delta / 2.
    const Observables m = one_pool(2, 1e6, true);
    Eigen::MatrixXd design(2, 1);
    design << 1, -1;
    const DropTests tests(m, 20000);
    const double p = tests(design, 1, 3.841, 0.0).p_noise;
    INFO("p " << p << " against " << gsl_cdf_chisq_Q(3.841 / 2, 1));
    CHECK(p == Approx(gsl_cdf_chisq_Q(3.841 / 2, 1)).margin(0.008)); // 0.166
}

TEST_CASE("a candidate whose columns the free ones span keeps the laws", "[diagnose]") {
    // Its drawn drops are all 0, so any drop (a nonlinear refit's) would beat them all.
    const Observables m = one_pool(8, 2.0, false);
    Eigen::MatrixXd design(8, 2);
    design.col(0) << 1, 2, 3, 4, 5, 6, 7, 8;
    design.col(1) = 1e-3 * design.col(0);
    const DropTests tests(m, 2000);
    CHECK(tests(design, 1, 4.0, 8.0).p_noise == gsl_cdf_chisq_Q(4.0, 1));
}

TEST_CASE("a pool whose observables disagree on their estimate is refused", "[diagnose]") {
    Observables m = one_pool(3, 2.0, false);
    m.noise_dof[2] = 4.0;
    REQUIRE_THROWS_WITH(DropTests(m, 100), Catch::Contains("row 2") && Catch::Contains("pool 0"));
}

TEST_CASE("one row whose noise has 2 degrees of freedom drops by an F(1, 2) variable",
          "[diagnose]") {
    // w = z / sqrt(u), u ~ chi2_2 / 2: w^2 is F(1, 2), the row's own test (a t of 2 degrees of
    // freedom squared). A drop of 18.51 is at its 5% point; the chi-square law would say 2e-5.
    const Observables m = one_pool(1, 2.0, false);
    Eigen::MatrixXd design(1, 1);
    design << 1.0;
    const DropTests tests(m, 20000);
    CHECK(tests(design, 1, 18.51, 0.0).p_noise == Approx(0.05).margin(0.005));
}

TEST_CASE("in one pool the drawn lack-of-fit test is the F law", "[diagnose]") {
    // u scales drop and remainder alike, so their ratio is F(k, dof after) whatever the
    // estimate's degrees of freedom.
    const Observables m = one_pool(12, 2.0, false);
    Eigen::MatrixXd design(12, 2);
    design.col(0).setOnes();
    for (int i = 0; i < 12; ++i)
        design(i, 1) = std::sin(0.7 * i);
    const DropTests tests(m, 20000);
    const double F = gsl_cdf_fdist_Qinv(0.05, 1, 10);
    CHECK(tests(design, 1, F, 10.0).p_lack_of_fit == Approx(0.05).margin(0.005));
}

TEST_CASE("correlated draws: independent rows declared give the F law, fully correlated rows "
          "the F law of one row",
          "[diagnose]") {
    // 6 rows of one pool, their noise estimated from 4 vectors (24 degrees of freedom).
    Observables m = one_pool(6, 24.0, false);
    const double c = gsl_cdf_fdist_Qinv(0.05, 6, 24) * 6; // chi2 with P(F(6, 24) >= c / 6) = 0.05
    const Eigen::MatrixXd none(6, 0);
    m.noise_covariance.assign(36, 0.0);
    for (int i = 0; i < 6; ++i)
        m.noise_covariance[size_t(i * 6 + i)] = 1.0;
    {
        const DropTests tests(m, 20000);
        REQUIRE(tests.drawn());
        CHECK(tests.p_residual(none, c) == Approx(0.05).margin(0.005));
    }
    // Rows that move as one: the residual is one normal repeated, the floor 4 vectors' worth,
    // so chi2 / 6 is F(1, 4); the independent law would put that chi2 at p = 0.05.
    m.noise_covariance.assign(36, 1.0);
    const DropTests tests(m, 20000);
    const double p_one_row = gsl_cdf_fdist_Q(c / 6, 1, 4);
    CHECK(p_one_row > 0.15); // 0.188
    CHECK(tests.p_residual(none, c) == Approx(p_one_row).margin(0.012));
    // A matrix that is no correlation is refused.
    m.noise_covariance[1] = 0.5; // not symmetric
    CHECK_THROWS_AS(DropTests(m, 100), mush::RuntimeFailure);
}

TEST_CASE("correlated draws of a centred pool declared independent are the centred draws",
          "[diagnose]") {
    // The centred 2-row pool above with its covariance declared: rows that are each other's
    // negative, each of variance 1 in the pooled floor's unit. Its drop along (1, -1) is
    // 2 x chi-square of 1, as without the covariance.
    // (1000 degrees of freedom: the floor's estimate is drawn vector by vector, 1000 of them.)
    Observables m = one_pool(2, 1000, true);
    m.noise_covariance = {1.0, -1.0, -1.0, 1.0};
    Eigen::MatrixXd design(2, 1);
    design << 1, -1;
    const DropTests tests(m, 20000);
    CHECK(tests(design, 1, 3.841, 0.0).p_noise ==
          Approx(gsl_cdf_chisq_Q(3.841 / 2, 1)).margin(0.008)); // 0.166
    // A covariance of another size is refused.
    m.noise_covariance = {1.0};
    CHECK_THROWS_AS(DropTests(m, 100), mush::RuntimeFailure);
}

TEST_CASE("the verdict's drawn p after a fit on one column is the F law of what is left",
          "[diagnose]") {
    // 8 independent rows over an estimate of 16 degrees of freedom, one free column: what the
    // fit leaves is chi-square of 7 over u, so chi2 / 7 is F(7, 16).
    Observables m = one_pool(8, 16.0, false);
    m.noise_covariance.assign(64, 0.0);
    for (int i = 0; i < 8; ++i)
        m.noise_covariance[size_t(i * 8 + i)] = 1.0;
    Eigen::MatrixXd design(8, 1);
    design.col(0) << 1, 2, -1, 0.5, 3, -2, 1, 0;
    const DropTests tests(m, 20000);
    const double c = 7 * gsl_cdf_fdist_Qinv(0.05, 7, 16);
    CHECK(tests.p_residual(design, c) == Approx(0.05).margin(0.005));
    // Sharing the residual with the floor's estimate (a prediction that averages some of the
    // floor's assemblies) thins the tail: the residual and u grow together.
    m.noise_residual_share = 0.5;
    const DropTests shared(m, 20000);
    CHECK(shared.p_residual(design, c) < 0.05);
}

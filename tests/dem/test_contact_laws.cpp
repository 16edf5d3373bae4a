// Contact laws in isolation: Fig. 2a's branches, shear spring with Coulomb limit, PFC rolling
// resistance and its effective radius, parallel bond breakage.
#include "contact/normal_elastic_plastic.hpp"
#include "contact/normal_linear.hpp"
#include "contact/parallel_bond.hpp"
#include "contact/rolling_resistance.hpp"
#include "contact/shear_coulomb.hpp"
#include "common/error.hpp"

#include <catch2/catch.hpp>

using namespace mush::dem;

TEST_CASE("Fig. 2a: elastic, plastic, unload to U_res, reload elastic, rejoin the plastic line") {
    const double ke = 4e-3, kp = 1e-7, Uy = 4.4e-6;
    ElasticPlasticNormal law(ke, kp, Uy);
    NormalHistory h;
    CHECK(law.force(0.5 * Uy, h) == Approx(ke * 0.5 * Uy));
    CHECK(h.residual_overlap == 0);
    const double U1 = 3 * Uy, F1 = ke * Uy + kp * 2 * Uy;
    CHECK(law.force(U1, h) == Approx(F1).epsilon(1e-15));
    const double Ures = U1 - F1 / ke;
    CHECK(h.residual_overlap == Approx(Ures).epsilon(1e-14));
    // Unloading is elastic and history is kept.
    CHECK(law.force(U1 - 0.5 * Uy, h) == Approx(F1 - ke * 0.5 * Uy));
    CHECK(law.force(0.5 * Ures, h) == 0);
    CHECK(h.residual_overlap == Approx(Ures).epsilon(1e-14));
    // Reloading past the old maximum continues on the plastic line.
    CHECK(law.force(U1, h) == Approx(F1).epsilon(1e-14));
    CHECK(law.force(4 * Uy, h) == Approx(ke * Uy + kp * 3 * Uy).epsilon(1e-14));
    CHECK_THROWS_AS(ElasticPlasticNormal(1e-3, 2e-3, 1e-6), mush::InputError);
}

TEST_CASE("shear spring: incremental, capped at mu F_n, keeps the sign") {
    ShearCoulomb s(2e-3, 0.05);
    double fs = 0;
    CHECK_FALSE(s.update(fs, 1e-6, 1e-3, 1.0)); // -2e-12 N, far below the limit
    CHECK(fs == Approx(-2e-12));
    CHECK(s.update(fs, 1.0, 100.0, 1.0));
    CHECK(fs == Approx(-0.05));
    CHECK(s.update(fs, -1.0, 1000.0, 2.0));
    CHECK(fs == Approx(0.1));
}

TEST_CASE("rolling resistance: k_r = k_s R^2, limit mu_r R F_n, wall radius is the circle's") {
    RollingResistance rr(0.5);
    CHECK(RollingResistance::effective_radius(1.0, 1.0) == Approx(0.5));
    double m = 0;
    rr.update(m, 1.0, 1e-6, 2.0, 0.5, 10.0);
    CHECK(m == Approx(-2.0 * 0.25 * 1e-6));
    rr.update(m, 1.0, 1e6, 2.0, 0.5, 10.0);
    CHECK(m == Approx(-0.5 * 0.5 * 10.0));
}

TEST_CASE("parallel bond: stiffness from area, breaks in tension") {
    ParallelBondParameters p;
    p.normal_stiffness_per_area = 13;
    p.tensile_strength = 1.0;
    const BondSection s = bond_section(p, 2e-5, 3e-5, 1.0);
    CHECK(s.radius == Approx(1e-5));
    CHECK(s.area == Approx(2e-5));
    ParallelBond b;
    // Pull apart at 1 m/s for 1 ms: F_n = -13 * 2e-5 * 1e-3 N, stress 0.013 Pa < 1 Pa.
    CHECK_FALSE(update_parallel_bond(b, p, s, 1.0, 0, 0, 1e-3));
    CHECK(b.normal_force == Approx(-13 * 2e-5 * 1e-3));
    CHECK(update_parallel_bond(b, p, s, 1.0, 0, 0, 1.0));
    CHECK(b.broken);
}

TEST_CASE("linear law with an installed reference overlap (stress-free membrane)") {
    const LinearNormal law(0.013);
    NormalHistory fresh, installed;
    installed.residual_overlap = 3e-6; // the overlap the generation left, m
    CHECK(law.force(3e-6, fresh) == Approx(0.013 * 3e-6).epsilon(1e-14));
    CHECK(law.force(3e-6, installed) == 0.0);             // carries nothing as installed
    CHECK(law.force(2e-6, installed) == 0.0);             // nor when it opens
    CHECK(law.force(4e-6, installed) == Approx(0.013 * 1e-6).epsilon(1e-12)); // pushes back
    CHECK(law.elastic_energy(4e-6, installed) == Approx(0.5 * 0.013 * 1e-12).epsilon(1e-12));
    CHECK(law.elastic_energy(2e-6, installed) == 0.0);
}

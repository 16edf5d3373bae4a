#include "common/error.hpp"
#include "lbm/units.hpp"

#include <catch2/catch.hpp>

using mush::lbm::Units;

TEST_CASE("paper's liquid (Table 4, simulation B) gives tau near 1.34") {
    const Units u = Units::from_physical(40e-6, 6.66e-4, 2948, 1.99e-3, 1.0);
    // nu = 6.75e-7 m^2/s; nu_lattice = nu dt / dx^2 = 0.2810; tau = 3 nu_lattice + 0.5
    CHECK(u.kinematic_viscosity() == Approx(1.99e-3 / 2948));
    CHECK(u.tau() == Approx(3.0 * (1.99e-3 / 2948) * 6.66e-4 / (40e-6 * 40e-6) + 0.5));
    CHECK(u.tau() == Approx(1.343).epsilon(1e-3));
    // Eq. 10: dp per unit lattice density change is rho0 c_s^2, c_s^2 = dx^2 / (3 dt^2)
    CHECK(u.pressure_scale() == Approx(2948 * 40e-6 * 40e-6 / (3 * 6.66e-4 * 6.66e-4)));
}

TEST_CASE("tau <= 1/2 is refused with the numbers") {
    try {
        Units::from_physical(40e-6, 1e-16, 2948, 1.99e-3, 1.0);
        FAIL("accepted tau <= 0.5");
    } catch (const mush::InputError& e) {
        const std::string m = e.what();
        CHECK(m.find("tau") != std::string::npos);
        CHECK(m.find("0.5") != std::string::npos);
        CHECK(m.find("dt = 1e-16") != std::string::npos);
    }
    CHECK_THROWS_AS(Units::from_physical(-1, 1, 1, 1, 1), mush::InputError);
}

TEST_CASE("lattice Mach warning above 0.1 names the speed and Mach number") {
    const Units u = Units::from_physical(40e-6, 6.66e-4, 2948, 1.99e-3, 1.0);
    const double cs = u.velocity_scale() / std::sqrt(3.0);
    CHECK(u.mach_warning(0.05 * cs, "plate").empty());
    const std::string w = u.mach_warning(0.2 * cs, "plate");
    CHECK(w.find("Mach 0.2") != std::string::npos);
    CHECK(w.find("plate") != std::string::npos);
}

TEST_CASE("dt_for_tau inverts tau") {
    const double dt = Units::dt_for_tau(0.9, 1e-4, 1000, 1e-3);
    CHECK(Units::from_physical(1e-4, dt, 1000, 1e-3, 1).tau() == Approx(0.9));
}

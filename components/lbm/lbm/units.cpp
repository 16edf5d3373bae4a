#include "lbm/units.hpp"

#include "common/error.hpp"

#include <cmath>
#include <sstream>

namespace mush::lbm {

namespace {
void require_positive(double v, const char* name, const char* unit) {
    if (!(v > 0) || !std::isfinite(v)) {
        std::ostringstream os;
        os << "LBM units: " << name << " = " << v << " " << unit << " must be positive and finite";
        throw InputError(os.str());
    }
}
} // namespace

Units Units::from_physical(double dx_m, double dt_s, double rho0_kg_m3, double mu_pa_s,
                           double thickness_m) {
    require_positive(dx_m, "dx", "m");
    require_positive(dt_s, "dt", "s");
    require_positive(rho0_kg_m3, "rho0", "kg/m^3");
    require_positive(mu_pa_s, "dynamic viscosity", "Pa s");
    require_positive(thickness_m, "thickness", "m");
    Units u{dx_m, dt_s, rho0_kg_m3, mu_pa_s, thickness_m};
    const double tau = u.tau();
    if (!(tau > 0.5 + 1e-9)) { // tau = 1/2 is zero viscosity: no stable lattice
        std::ostringstream os;
        os.precision(6);
        os << "LBM units: dx = " << dx_m << " m, dt = " << dt_s << " s, nu = mu/rho0 = "
           << u.kinematic_viscosity() << " m^2/s give tau = " << tau
           << " which must exceed 0.5 (lattice viscosity " << u.lattice_viscosity()
           << "); increase dt or decrease dx";
        throw InputError(os.str());
    }
    return u;
}

double Units::dt_for_tau(double tau, double dx_m, double rho0_kg_m3, double mu_pa_s) {
    if (!(tau > 0.5)) {
        std::ostringstream os;
        os << "LBM units: requested tau = " << tau << " must exceed 0.5";
        throw InputError(os.str());
    }
    return (tau - 0.5) / 3.0 * dx_m * dx_m / (mu_pa_s / rho0_kg_m3);
}

double Units::lattice_mach(double speed_m_s) const {
    return std::abs(speed_m_s) / velocity_scale() / std::sqrt(1.0 / 3.0);
}

std::string Units::mach_warning(double speed_m_s, const std::string& what) const {
    const double ma = lattice_mach(speed_m_s);
    if (!(ma > 0.1))
        return {};
    std::ostringstream os;
    os.precision(4);
    os << "warning: " << what << " speed " << speed_m_s << " m/s is " << speed_m_s / velocity_scale()
       << " in lattice units, lattice Mach " << ma << " > 0.1 (dx = " << dx << " m, dt = " << dt
       << " s, lattice sound speed " << std::sqrt(sound_speed_squared())
       << " m/s): compressibility errors grow as Ma^2; reduce dt";
    return os.str();
}

std::string Units::describe() const {
    std::ostringstream os;
    os.precision(6);
    os << "dx = " << dx << " m, dt = " << dt << " s, rho0 = " << rho0 << " kg/m^3, mu = " << viscosity
       << " Pa s, nu = " << kinematic_viscosity() << " m^2/s, thickness = " << thickness
       << " m, tau = " << tau();
    return os.str();
}

} // namespace mush::lbm

#pragma once
// coupled.settling_disk: a disk settling under gravity in a closed channel 4 diameters wide,
// density ratio rho_s/rho = 1.5 (Yu et al. 2002, Wachs 2009): Re_ref = u_ref d / nu = 346.8 with
// u_ref = sqrt(pi d / 2 (rho_s/rho - 1) g) sets g; the terminal Reynolds number U_t d / nu is
// compared with 259.5. The DEM carries gravity with buoyancy (the LBM liquid has no gravity), the
// liquid acts through the PSM mapping at the disk's full radius.
#include "common/validation.hpp"

#include <string>

namespace mush::coupled {

struct SettlingDiskSettings {
    int nodes_per_diameter = 24;          // <= 32 (the limit)
    double diameter = 1e-3;               // m
    double rho0 = 1000, viscosity = 1e-3; // kg/m^3, Pa s
    double density_ratio = 1.5;
    double reynolds_ref = 346.8;  // u_ref d / nu
    double lattice_u_ref = 0.134; // u_ref in lattice units (sets dt)
    double height_diameters = 24; // channel height / d
    double start_diameters = 4;   // start: this far below the top
    double travel_diameters = 16; // run until it has fallen about this far at Re_t = 259.5
    double timeout_s = 600;
    std::string scheme = "serial"; // coupling.scheme: serial or parallel (forces one step late)
};

validation::CaseResult run_settling_disk(const std::string& dem_exe, const std::string& lbm_exe,
                                         const std::string& case_name,
                                         const SettlingDiskSettings& settings = {});

} // namespace mush::coupled

#include "register.hpp"

#include "consolidation.hpp"
#include "settling_disk.hpp"

namespace mush::coupled {

void register_validation(mush::validation::Registry& r) {
    const char* consolidation =
        "1D Terzaghi consolidation of a disk column in the LBM liquid: t_50 and the p profile "
        "at T_v = 0.2 against the series, c_v from the measured k and E_oed";
    r.add({"coupled.consolidation.lbm_mush", consolidation, [] {
               return run_consolidation("mush-dem", "mush-lbm", "coupled.consolidation.lbm_mush");
           }});
    r.add({"coupled.consolidation.darcy_mush", consolidation, [] { return run_consolidation("mush-dem", "mush-darcy", "coupled.consolidation.darcy_mush"); }});
    r.add({"coupled.consolidation.lbm_lammps", consolidation, [] { return run_consolidation("mush-dem-lammps", "mush-lbm", "coupled.consolidation.lbm_lammps"); }});
    r.add({"coupled.consolidation.darcy_lammps", consolidation, [] { return run_consolidation("mush-dem-lammps", "mush-darcy", "coupled.consolidation.darcy_lammps"); }});
    // The name for the case: the same run with the default components.
    r.add({"coupled.consolidation", consolidation,
           [] { return run_consolidation("mush-dem", "mush-lbm", "coupled.consolidation"); }});
    r.add({"coupled.settling_disk",
           "a disk (rho_s/rho = 1.5) settling in a channel 4 d wide: terminal Re against 259.5 "
           "(Wachs 2009)",
           [] { return run_settling_disk("mush-dem", "mush-lbm", "coupled.settling_disk"); }});
    r.add({"coupled.settling_disk.parallel",
           "the same disk with coupling.scheme = parallel (the DEM takes each step with the "
           "liquid's forces of the step before): terminal Re against 259.5",
           [] {
               SettlingDiskSettings s;
               s.scheme = "parallel";
               return run_settling_disk("mush-dem", "mush-lbm", "coupled.settling_disk.parallel",
                                        s);
           }});
}

} // namespace mush::coupled

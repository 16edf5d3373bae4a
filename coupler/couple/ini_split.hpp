#pragma once
// A coupled run's INI holds every component's sections. Sections named after a role ([dem],
// [dem.contact], [lbm], ...) go to that component unchanged; [dem:sample] goes to the DEM as its
// [sample] (components may share section names, such as [run]); the rest are the coupler's own.
// On the command line likewise: --dem.dt=..., --dem:sample.scale=... .
#include <map>
#include <string>
#include <vector>

namespace mush::coupler {

struct SplitConfig {
    std::map<std::string, std::string> per_role; // role -> INI text of its sections
    std::string own;                             // the coupler's sections
    std::map<std::string, std::vector<std::string>> role_overrides; // --dem.x=... per role
    std::vector<std::string> own_args; // everything else on the command line
};

SplitConfig split_config(const std::vector<std::string>& ini_files,
                         const std::vector<std::string>& args,
                         const std::vector<std::string>& roles);

} // namespace mush::coupler

#pragma once
// The LBM side of a coupled run (the loop in coupler/exchange/endpoint.hpp): receive solid
// fraction, solid velocity and node kinds, advance one LBM step, publish the hydrodynamic force
// per node and the pressure change, repeat until "stop".
#include <functional>
#include <string>

namespace mush::lbm {

class Solver;

struct CoupledModeHooks {
    std::function<void(long coupling_step)> after_step;
    std::function<void(long coupling_step)> checkpoint;
};

long run_coupled(Solver& solver, const std::string& prefix, double timeout_s,
                 const CoupledModeHooks& hooks = {});

} // namespace mush::lbm

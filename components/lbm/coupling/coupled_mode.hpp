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
    // Called when the coupler asks for a checkpoint: write the state after `coupling_step` to
    // exchange::checkpoint_path(couple.checkpoint_dir, coupling_step).
    std::function<void(long coupling_step)> checkpoint;
};

long run_coupled(Solver& solver, const std::string& prefix, double timeout_s,
                 const CoupledModeHooks& hooks = {}, double startup_timeout_s = 3600.0);

} // namespace mush::lbm

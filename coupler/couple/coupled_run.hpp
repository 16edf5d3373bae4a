#pragma once
// One coupled run: the coupler's loop over coupling steps (serial staggered or parallel scheme,
// see docs/coupling.md). It owns the four channels, the two component processes and the mapping.
#include "lattice_geometry.hpp"
#include "mapping.hpp"

#include <filesystem>
#include <string>
#include <vector>

namespace mush {
class RunDirectory;
class Summary;
} // namespace mush

namespace mush::coupler {

struct ComponentLaunch {
    std::string role;              // "dem" or "lbm"
    std::string executable;        // resolved path or name on PATH
    std::vector<std::string> args; // its INI file and overrides (coupling args are added)
};

struct CoupledRunConfig {
    LatticeGeometry lattice;
    MappingOptions mapping;
    long steps = 10;                 // coupling steps
    double timeout_s = 10.0;         // a silent peer is hung after this
    double startup_timeout_s = 3600; // patience for the DEM's first state (sample generation)
    size_t capacity_bytes = 64u << 20;
    std::filesystem::path record_dir; // keep every exchanged buffer as .h5 (empty: off)
    std::filesystem::path dump_dir;   // keep the last buffer of each channel as .h5 (empty: off)
    ComponentLaunch dem, lbm;
    long checkpoint_every = 0; // coupling steps between coordinated checkpoints (0: off)
    long restart_step = -1;    // >= 0: resume from the checkpoint set of this step
    // Parallel scheme: the DEM advances step k with the liquid's forces of step k - 1 while the
    // LBM takes step k on the grains of step k - 1 (both solvers at once; zero forces for the
    // first step). Serial (false): the DEM waits for step k's forces, the paper's order.
    bool parallel = false;
};

// The last consistent checkpoint set of a run directory (-1 if none).
long latest_checkpoint(const std::filesystem::path& run_dir);

// Seconds spent in the coupled loop (start-up, e.g. the DEM's sample generation, excluded).
struct CoupledRunTimings {
    double mapping_s = 0, exchange_s = 0, waiting_s = 0, total_s = 0;
    double dem_s = 0, lbm_s = 0; // the waiting, split by the solver waited for
};

// Runs the whole coupled simulation; throws RuntimeFailure naming the failed component, how it
// failed and the last coupling step, after stopping the other component.
CoupledRunTimings run_coupled(const CoupledRunConfig& cfg, RunDirectory& rd, Summary& summary);

} // namespace mush::coupler

#pragma once
// mush-dem --run.mode=column: a disk column in a box with a servo lid, for oedometric loading
// and 1D consolidation (coupler/validation/consolidation.cpp). Stages (column.stage):
//   generate     place and compress the disks to column.preload, settle; write column.h5
//   load         then raise the lid stress by column.load without liquid (local damping) and
//                settle: the oedometric modulus E_oed = load / (dh / h) in N/m (2D)
//   consolidate  raise the lid stress by column.load and run undamped, coupled to the liquid
//                through mush-couple (or column.steps standalone); lid height and stress per step
//   hold         coupled, the grains held in place (velocities zero): liquid through a fixed pack
// The sample comes from run.input (a column.h5) or is generated first.
#include "common/options.hpp"

namespace mush::dem::app {

int column_command(const mush::Options& o);

} // namespace mush::dem::app

#pragma once
// Every option of mush-dem (INI sections [sample], [generate], [dem], [shear], [output]) declared
// once with unit, default and range, and turned into the library's structs. The paper's samples
// A-D (Tables 1 and 3) are presets: `sample.preset = C` fills every [sample] key not set by hand.
#include "common/options.hpp"
#include "generate/sample.hpp"
#include "simulation.hpp"

namespace mush::dem::app {

void declare_options(mush::Options& opts);
// Sample and generation settings (preset applied), shear-stage parameters inside spec.shear.
SampleSpec sample_spec(const mush::Options& opts);
Parameters shear_parameters(const mush::Options& opts);

} // namespace mush::dem::app

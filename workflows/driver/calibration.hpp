#pragma once
// `mush run FILE.ini` of a workflow of kind = calibration: for each workflow it lists, the value
// of one option (e.g. dem:generate.friction) that brings one figure of that workflow's summary
// (e.g. generate:packing_fraction_measurement_circles) to its target, each evaluation a staged
// run of the workflow into the calibration's folder (calibration_search.hpp for the search).
#include "workflow_file.hpp"

#include <string>
#include <vector>

namespace mush::driver {

// Exit status 0 when every workflow converged, 1 when one did not (the summary says which and
// why); the folder is written either way.
int run_calibration(const WorkflowFile& wf, const std::string& out,
                    const std::vector<std::string>& pass, bool force);

} // namespace mush::driver

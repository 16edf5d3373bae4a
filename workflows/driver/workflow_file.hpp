#pragma once
// A workflow INI file: its [workflow] section (kind, description) tells the driver which program
// runs it; every other section belongs to that program and is checked by it (unknown keys are its
// errors, reported with this file's name).
#include <map>
#include <string>
#include <vector>

namespace mush::driver {

struct WorkflowFile {
    std::string path;
    std::string kind;        // "coupled", "dem", "lbm", ...
    std::string description; // one line for `mush list`
    std::string body;        // the file without its [workflow] section
    std::vector<std::string> stages; // [workflow] stages = generate, shear, analyse (optional)
    // [workflow] lattice_margin (m): the shear stage's lattice covers the generated sample plus
    // this margin on every side (lattice.nx, ny, origin_x, origin_y set from it); < 0: as given.
    double lattice_margin_m = -1;
};

WorkflowFile read_workflow(const std::string& path);
// One [workflow] key, from the file or from `mush run FILE --workflow.key=value`; `where` names
// the source in the error for an unknown key or a bad value.
void apply_workflow_key(WorkflowFile& wf, const std::string& key, const std::string& value,
                        const std::string& where);

} // namespace mush::driver

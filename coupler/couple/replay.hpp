#pragma once
// Record and replay: a recorded run (mush-couple --record DIR) keeps every exchanged message as
// DIR/<step>_<message>.h5. Replay drives one component alone with the recorded inputs of its role
// and compares its outputs with the recorded ones: how a component, or an implementation swapped
// in for it, is tested standalone.
#include <filesystem>
#include <string>
#include <vector>

namespace mush::coupler {

struct ReplayDifference {
    std::string dataset;
    double max_abs = 0;      // largest |replayed - recorded|
    double max_recorded = 0; // largest |recorded|, for scale
};

struct ReplayReport {
    long steps = 0;
    std::vector<ReplayDifference> differences;
    double max_relative() const;
};

// `role` is "dem" or "lbm"; `executable` and its `args` (INI and overrides) start the component.
ReplayReport replay(const std::filesystem::path& record_dir, const std::string& role,
                    const std::string& executable, const std::vector<std::string>& args,
                    const std::filesystem::path& out_dir, double timeout_s);

} // namespace mush::coupler

#pragma once
// A program the driver runs in the foreground, its progress and ETA on the user's terminal.
#include <string>
#include <vector>

namespace mush::driver {

// Runs argv[0] with argv and returns its exit status; a signal is reported as 128 + signal,
// as shells do. Throws RuntimeFailure when it cannot be started.
int run_foreground(const std::vector<std::string>& argv);

} // namespace mush::driver

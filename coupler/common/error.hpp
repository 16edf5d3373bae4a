#pragma once
// Two error channels, as preCICE has them:
//  - InputError: a user's mistake (bad key, value, file). The message names the input, the value
//    and what is allowed; executables print it and exit with status 2.
//  - RuntimeFailure: something went wrong while running (peer died, disk full, NaN). Exit status 1.
// Internal invariants use assert(), which release builds drop.
#include <stdexcept>
#include <string>

namespace mush {

struct InputError : std::runtime_error {
    using std::runtime_error::runtime_error;
};

struct RuntimeFailure : std::runtime_error {
    using std::runtime_error::runtime_error;
};

// Runs `body` and turns mush's exceptions into a one-line message on stderr and an exit status:
// 0 success, 1 runtime failure, 2 bad input. Every executable's main() is one call to this.
int run_main(const char* program, int (*body)(int, char**), int argc, char** argv);

} // namespace mush

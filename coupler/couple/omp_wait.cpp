#include "omp_wait.hpp"

#include <cstdlib>
#include <unistd.h>

namespace mush::coupler {

void apply_default_omp_wait(char** argv) {
    if (std::getenv("GOMP_SPINCOUNT") || std::getenv("OMP_WAIT_POLICY"))
        return;
    ::setenv("GOMP_SPINCOUNT", default_gomp_spincount, 1);
    // Same process id, same arguments: supervisors and tests that hold the pid are unaffected.
    ::execv("/proc/self/exe", argv);
    // exec failed (no /proc): the children still get the setting through the environment.
}

} // namespace mush::coupler

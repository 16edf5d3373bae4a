#pragma once
// The `threads` key every OpenMP executable of mush takes: a component's own thread count, so
// that a coupled run can give each process what its size pays for (OMP_NUM_THREADS reaches all
// three processes alike). Header-only: each executable links OpenMP itself.
#include "common/options.hpp"

#ifdef _OPENMP
#include <omp.h>
#endif

namespace mush {

inline void declare_threads(Options& o) {
    o.integer("threads", 0, "1", "OpenMP threads (0: OMP_NUM_THREADS)", 0, 1024);
}

// After parsing: a nonzero `threads` sets this process's team size.
inline void apply_threads(const Options& o) {
#ifdef _OPENMP
    if (o.get_integer("threads") > 0)
        omp_set_num_threads(static_cast<int>(o.get_integer("threads")));
#else
    (void)o;
#endif
}

} // namespace mush

#pragma once
// Index loops that fork an OpenMP team only when more than one thread will share the work.
//
// An `if` clause on `#pragma omp parallel` does not keep a loop out of libgomp: a region whose
// clause is false still starts a team of one, and each of its barriers ends in a futex
// wake-up system call. An ensemble member of the grain-liquid diagnosis runs every process at
// one thread; its mush-dem made 80 such calls per coupling step (perf, 600 grains), for about
// 3% of the member's time. These helpers take a plain loop instead.
//
// At one thread both paths give the same numbers bit for bit: `sum_over` adds the terms into
// its own zero, as the private copy of an OpenMP reduction does, and returns that sum for the
// caller to add once.
#include <cstdint>
#ifdef _OPENMP
#include <omp.h>
#endif

namespace mush {

// True when work the caller finds big enough for threads has more than one to run on.
inline bool fork_team(bool big_enough) {
#ifdef _OPENMP
    return big_enough && omp_get_max_threads() > 1;
#else
    (void)big_enough;
    return false;
#endif
}

// body(i) for i in [0, n), statically scheduled over a team when fork_team(big_enough).
template <class Body>
void for_each_index(int64_t n, bool big_enough, Body&& body) {
    if (fork_team(big_enough)) {
#pragma omp parallel for schedule(static)
        for (int64_t i = 0; i < n; ++i)
            body(i);
    } else {
        for (int64_t i = 0; i < n; ++i)
            body(i);
    }
}

// The sum of body(i) over [0, n) (a `reduction(+)` loop), the same way.
template <class Body>
double sum_over(int64_t n, bool big_enough, Body&& body) {
    double sum = 0;
    if (fork_team(big_enough)) {
#pragma omp parallel for schedule(static) reduction(+ : sum)
        for (int64_t i = 0; i < n; ++i)
            sum += body(i);
    } else {
        for (int64_t i = 0; i < n; ++i)
            sum += body(i);
    }
    return sum;
}

} // namespace mush

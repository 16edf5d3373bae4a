#pragma once
// The pool that runs ensemble members (child processes, one core's work each) a few at a time.
#include <cstddef>
#include <functional>

namespace mush::diagnose::grain_liquid {

// Calls fn(i) once for each i in [0, n), at most `workers` at a time, except for the last job
// of a batch whose last round would hold it alone (n = k workers + 1): it starts as soon as it
// is the only one left, beside the previous round's. Each call runs with one OpenMP thread. An
// exception from fn is rethrown after every started call has returned (the first one thrown).
void run_pooled(size_t n, int workers, const std::function<void(size_t)>& fn);

} // namespace mush::diagnose::grain_liquid

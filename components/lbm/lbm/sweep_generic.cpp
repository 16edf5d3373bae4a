// The row sweep for baseline x86-64 (whatever the build's -march gives).
#define MUSH_LBM_ISA generic
#define MUSH_LBM_SWEEP_NAME sweep_generic
#include "lbm/sweep.hpp"
#include "lbm/sweep_impl.hpp"

namespace mush::lbm {

bool cpu_has_avx2() {
#if defined(__x86_64__) && defined(__GNUC__) && defined(MUSH_LBM_HAVE_AVX2_BUILD)
    return __builtin_cpu_supports("avx2");
#else
    return false;
#endif
}

bool cpu_has_avx512() {
#if defined(__x86_64__) && defined(__GNUC__) && defined(MUSH_LBM_HAVE_AVX512_BUILD)
    return __builtin_cpu_supports("avx512f");
#else
    return false;
#endif
}

#ifndef MUSH_LBM_HAVE_AVX2_BUILD
void sweep_avx2(const SweepSetup& s) { sweep_generic(s); }
#endif
#ifndef MUSH_LBM_HAVE_AVX512_BUILD
void sweep_avx512(const SweepSetup& s) { sweep_avx2(s); }
#endif

} // namespace mush::lbm

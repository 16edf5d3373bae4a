// The row sweep compiled for AVX-512 (8 doubles per vector); used when the CPU has AVX-512F.
// On the 2-core AMD EPYC of session 8 the forced PSM sweep ran 1.3-1.45x faster than the AVX2
// build (bench_lbm 1000 x 1000: 166 against 114 MLUPS): there the kernel is bound by its
// arithmetic, not by memory.
#define MUSH_LBM_ISA avx512
#define MUSH_LBM_SWEEP_NAME sweep_avx512
#include "lbm/sweep.hpp"
#include "lbm/sweep_impl.hpp"

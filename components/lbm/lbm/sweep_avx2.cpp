// The row sweep compiled with -mavx2 (4 doubles per vector); used when the CPU has AVX2.
#define MUSH_LBM_ISA avx2
#define MUSH_LBM_SWEEP_NAME sweep_avx2
#include "lbm/sweep.hpp"
#include "lbm/sweep_impl.hpp"

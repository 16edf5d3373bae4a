#pragma once
// The hot loop is compiled twice, for baseline x86-64 and for AVX2 (sweep_generic.cpp,
// sweep_avx2.cpp), and the solver picks one at run time. Everything the loop inlines lives in the
// inline namespace MUSH_LBM_ISA, so the two builds of the same inline functions get different
// symbol names and the linker can never hand AVX2 code to a CPU without it. Without FMA
// contraction (ISO C++ mode) both builds compute bit-identical results.
#ifndef MUSH_LBM_ISA
#define MUSH_LBM_ISA generic
#endif

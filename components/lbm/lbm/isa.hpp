#pragma once
// The hot loop is compiled three times, for baseline x86-64, AVX2 and AVX-512 (sweep_generic.cpp,
// sweep_avx2.cpp, sweep_avx512.cpp), and the solver picks one at run time. Everything the loop
// inlines lives in the inline namespace MUSH_LBM_ISA, so the builds of the same inline functions
// get different symbol names and the linker can never hand AVX2 or AVX-512 code to a CPU without
// it. Without FMA contraction all builds compute bit-identical results (ISO C++ mode leaves the
// AVX2 build uncontracted; the AVX-512 one says -ffp-contract=off, as GCC contracted there).
#ifndef MUSH_LBM_ISA
#define MUSH_LBM_ISA generic
#endif

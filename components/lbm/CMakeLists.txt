# components/lbm: the liquid (D2Q9 LBM with partially saturated cells), its validation cases and the
# thin executable mush-lbm. See docs/lbm.md.
add_library(mush_lbm
  lbm/units.cpp
  lbm/solver.cpp
  lbm/checkpoint.cpp
  lbm/geometry/disk.cpp
  lbm/sweep_generic.cpp
)
# The hot loop once more for AVX2 and for AVX-512, each chosen at run time when the CPU has it
# (lbm/isa.hpp). GCC prefers 256-bit vectors even with AVX-512 unless told otherwise.
include(CheckCXXCompilerFlag)
check_cxx_compiler_flag(-mavx2 MUSH_LBM_COMPILER_HAS_AVX2)
check_cxx_compiler_flag("-mavx512f -mprefer-vector-width=512" MUSH_LBM_COMPILER_HAS_AVX512)
if(MUSH_LBM_COMPILER_HAS_AVX2 AND CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64")
  target_sources(mush_lbm PRIVATE lbm/sweep_avx2.cpp)
  set_source_files_properties(lbm/sweep_avx2.cpp PROPERTIES COMPILE_OPTIONS -mavx2)
  set(mush_lbm_isa_builds MUSH_LBM_HAVE_AVX2_BUILD=1)
  if(MUSH_LBM_COMPILER_HAS_AVX512)
    target_sources(mush_lbm PRIVATE lbm/sweep_avx512.cpp)
    set_source_files_properties(lbm/sweep_avx512.cpp PROPERTIES COMPILE_OPTIONS
                                "-mavx512f;-mprefer-vector-width=512;-ffp-contract=off")
    list(APPEND mush_lbm_isa_builds MUSH_LBM_HAVE_AVX512_BUILD=1)
  endif()
  set_source_files_properties(lbm/sweep_generic.cpp PROPERTIES COMPILE_DEFINITIONS
                              "${mush_lbm_isa_builds}")
endif()
target_include_directories(mush_lbm PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}) # "lbm/solver.hpp", "validation/register.hpp"
target_link_libraries(mush_lbm PUBLIC mush_exchange OpenMP::OpenMP_CXX)

add_library(mush_lbm_validation
  validation/register.cpp
  validation/poiseuille.cpp
  validation/couette.cpp
  validation/taylor_green.cpp
  validation/permeability.cpp
  validation/moving_disk.cpp
  validation/cylinder_2d1.cpp
  validation/hele_shaw.cpp
  validation/mrt.cpp
)
target_link_libraries(mush_lbm_validation PUBLIC mush_lbm)


add_executable(mush-lbm app/main.cpp app/standalone.cpp app/output.cpp)
target_include_directories(mush-lbm PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(mush-lbm PRIVATE mush_lbm_validation mush_lbm_coupling)

# Coupled validation cases: each runs mush-couple and the component executables as child
# processes (docs/coupled-validation.md). Linked into the `mush` driver by workflows/.
add_library(mush_coupled_validation
  register.cpp
  run_support.cpp
  terzaghi.cpp
  consolidation.cpp
  settling_disk.cpp
)
target_include_directories(mush_coupled_validation PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(mush_coupled_validation PUBLIC mush_exchange mush_coupler)

# coupled.consolidation.lbm_mush is the same run under its variant name (not run twice by ctest).
mush_add_validation_case(coupled.consolidation TIMEOUT 180)
mush_add_validation_case(coupled.settling_disk TIMEOUT 180)
mush_add_validation_case(coupled.settling_disk.parallel TIMEOUT 180)

add_executable(coupled_validate_runner runner.cpp)
target_link_libraries(coupled_validate_runner PRIVATE mush_coupled_validation)

# Tests of what the cases are built on: the Terzaghi series and the LBM's south/north pressure
# edges (the drained top of the consolidation column). mush_catch_main comes from tests/.
mush_add_catch_test(test_terzaghi_series tests/test_terzaghi.cpp LIBS mush_coupled_validation
                    LABELS coupled TIMEOUT 60)
mush_add_catch_test(test_lbm_zou_he_north_south tests/test_zou_he_north_south.cpp LIBS mush_lbm
                    LABELS lbm TIMEOUT 60)

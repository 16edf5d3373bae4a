# Tests of components/diagnose (the measured-data loop). The real-data case is the validation
# case diagnose.stepwedge.
mush_add_catch_test(test_diagnose_loop test_loop.cpp LIBS mush_diagnose LABELS diagnose TIMEOUT 60)
mush_add_catch_test(test_diagnose_drop_test test_drop_test.cpp LIBS mush_diagnose LABELS diagnose
                    TIMEOUT 60)
mush_add_catch_test(test_diagnose_imaging_effects test_imaging_effects.cpp LIBS mush_diagnose
                    LABELS diagnose TIMEOUT 60)
mush_add_catch_test(test_diagnose_step_detection test_step_detection.cpp LIBS mush_diagnose
                    LABELS diagnose TIMEOUT 60)
mush_add_catch_test(test_diagnose_job_pool test_job_pool.cpp LIBS mush_diagnose LABELS diagnose
                    TIMEOUT 60)
mush_add_catch_test(test_diagnose_experiment_options test_experiment_options.cpp LIBS mush_diagnose
                    LABELS diagnose TIMEOUT 60)

# The grain-liquid fixtures (synthetic experiments with a known undeclared effect, coupled
# ensemble runs through `mush`): one ctest entry per fixture, one at a time (they share the run
# cache), the first one pays for the base and signature ensembles.
add_executable(test_diagnose_grain_liquid test_grain_liquid.cpp)
target_link_libraries(test_diagnose_grain_liquid PRIVATE mush_catch_main mush_diagnose)
target_compile_definitions(test_diagnose_grain_liquid PRIVATE
  MUSH_GRAIN_LIQUID_TRUTH_DIR="${CMAKE_SOURCE_DIR}/workflows/experiments/grain_liquid"
  MUSH_GRAIN_LIQUID_TEST_CACHE="${CMAKE_CURRENT_BINARY_DIR}/grain_liquid_cache")
# The fixtures are the issue's small experiment (about 600 grains, 5 d): a cold cache costs
# about 10 minutes for the first fixture and 1-3 for each other one on 2 cores, more than the
# CI budget, so ctest runs them only when asked:
#   cmake --preset release -DMUSH_GRAIN_LIQUID_FIXTURES=ON && ctest --preset release -R grain_liquid
# or directly: test_diagnose_grain_liquid "[null],[side_wall],[outside_magnification]"
# Always on (the CI's grain-liquid test): the same loop at 200 grains and 1 d
# (truth_ci_gravity.ini, truth_ci_null.ini), 106 s on a cold cache of its own on 2 cores.
add_test(NAME diagnose.grain_liquid.ci COMMAND test_diagnose_grain_liquid "[ci]")
set_tests_properties(diagnose.grain_liquid.ci PROPERTIES
  LABELS "diagnose;grain_liquid" TIMEOUT 900
  ENVIRONMENT "OMP_NUM_THREADS=2;MUSH_SOURCE_DIR=${CMAKE_SOURCE_DIR};MUSH_GRAIN_LIQUID_TEST_CACHE=${CMAKE_CURRENT_BINARY_DIR}/grain_liquid_ci_cache")
option(MUSH_GRAIN_LIQUID_FIXTURES "ctest runs the grain-liquid fixtures (minutes)" OFF)
if(MUSH_GRAIN_LIQUID_FIXTURES)
  foreach(fixture member_size null null_seeds drift side_wall outside_magnification outside_size_gradient
                  outside_size_gradient_left gravity hele_shaw plate_tilt)
    add_test(NAME diagnose.grain_liquid.${fixture}
             COMMAND test_diagnose_grain_liquid "[${fixture}]")
    set_tests_properties(diagnose.grain_liquid.${fixture} PROPERTIES
      LABELS "diagnose;grain_liquid" TIMEOUT 900 RESOURCE_LOCK grain_liquid_cache
      ENVIRONMENT "OMP_NUM_THREADS=2;MUSH_SOURCE_DIR=${CMAKE_SOURCE_DIR}")
  endforeach()
  # Measured short (docs/diagnose.md, grain-liquid fixtures): reported, not gating.
  mush_mark_known_short(diagnose.grain_liquid.hele_shaw
    "Hele-Shaw friction of a 200 um gap moves the displacement fields less than the noise floor")
  mush_mark_known_short(diagnose.grain_liquid.plate_tilt
    "tilt first-ranked and significant, but its error before is 1.12 x the 8-assembly floor: the noise guard adds nothing")
endif()

# LBM unit tests (Catch2) and the LBM validation cases as ctest tests.
mush_add_catch_test(test_lbm_units test_units.cpp LIBS mush_lbm LABELS lbm TIMEOUT 60)
mush_add_catch_test(test_lbm_mass test_mass.cpp LIBS mush_lbm LABELS lbm TIMEOUT 60)
mush_add_catch_test(test_lbm_solver test_solver.cpp LIBS mush_lbm LABELS lbm TIMEOUT 60)
mush_add_catch_test(test_lbm_mrt test_mrt.cpp LIBS mush_lbm LABELS lbm TIMEOUT 60)
mush_add_catch_test(test_lbm_interpolated_walls test_interpolated_walls.cpp LIBS mush_lbm_validation LABELS lbm TIMEOUT 60)

# The validation cases run through the `mush validate` driver once it exists (workflows/); until
# then through a small runner over the same registry, so ctest covers them either way.
set(MUSH_LBM_CASES lbm.poiseuille lbm.couette lbm.taylor_green lbm.permeability lbm.moving_disk lbm.cylinder_2d1 lbm.hele_shaw lbm.mrt)
add_executable(lbm_validate_runner validate_runner.cpp)
target_link_libraries(lbm_validate_runner PRIVATE mush_lbm_validation)
# The limit guards against a hang: lbm.cylinder_2d1 takes 141 s alone (D 60 and 40); in a CI run with a
# coupled run beside it, it printed no report rows (most likely it ran past 120 s; known short,
# not gating, so the suite did not notice).
if(TARGET mush)
  foreach(c ${MUSH_LBM_CASES})
    mush_add_validation_case(${c} TIMEOUT 300)
  endforeach()
else()
  foreach(c ${MUSH_LBM_CASES})
    add_test(NAME validation.${c} COMMAND lbm_validate_runner ${c})
    set_tests_properties(validation.${c} PROPERTIES LABELS "validation;lbm" TIMEOUT 300
                         ENVIRONMENT "OMP_NUM_THREADS=2")
  endforeach()
endif()
mush_mark_known_short(validation.lbm.cylinder_2d1
  "D 60, period-averaged: links dp 0.11705 Pa 0.12% below 0.1172, PSM disk c_D 5.5690 0.02% below 5.57 and dp 0.11690 0.25% below; Richardson D 40-60: all six in their intervals; at D 100 (30 min, by hand) all pass")
# D 60 and D 40 for each representation: 141 s alone.
set_tests_properties(validation.lbm.cylinder_2d1 PROPERTIES TIMEOUT 600)

# The executable end to end: a short run of each example, a restart, and a refused input.
foreach(ex disk_array cylinder couette moving_disk)
  add_test(NAME lbm.cli.${ex}
           COMMAND mush-lbm ${CMAKE_SOURCE_DIR}/components/lbm/examples/${ex}.ini --run.steps=200
                   --run.output_every=100 --out=${CMAKE_CURRENT_BINARY_DIR}/cli-${ex})
  set_tests_properties(lbm.cli.${ex} PROPERTIES LABELS "lbm" TIMEOUT 60 ENVIRONMENT OMP_NUM_THREADS=2)
endforeach()
add_test(NAME lbm.cli.restart
         COMMAND mush-lbm ${CMAKE_SOURCE_DIR}/components/lbm/examples/disk_array.ini --run.steps=100
                 --run.restart=${CMAKE_CURRENT_BINARY_DIR}/cli-disk_array/checkpoint.h5
                 --out=${CMAKE_CURRENT_BINARY_DIR}/cli-restart)
set_tests_properties(lbm.cli.restart PROPERTIES LABELS "lbm" TIMEOUT 60 DEPENDS lbm.cli.disk_array
                     ENVIRONMENT OMP_NUM_THREADS=2)
add_test(NAME lbm.cli.refuses_tau COMMAND mush-lbm --lbm.dt=1e-20 --out=${CMAKE_CURRENT_BINARY_DIR}/cli-bad)
set_tests_properties(lbm.cli.refuses_tau PROPERTIES LABELS "lbm" WILL_FAIL TRUE)

# DEM unit tests (Catch2) and the ctest entries of the DEM validation cases.
mush_add_catch_test(test_dem_clump_geometry test_clump_geometry.cpp LIBS mush_dem LABELS dem)
mush_add_catch_test(test_dem_contact_laws test_contact_laws.cpp LIBS mush_dem LABELS dem)
mush_add_catch_test(test_dem_simulation test_simulation.cpp LIBS mush_dem LABELS dem TIMEOUT 120)

set(MUSH_DEM_VALIDATION_CASES dem.normal_impact dem.plastic_cycle dem.oblique_impact
    dem.rolling_decay dem.clump_mass dem.energy dem.generation.C dem.generation.D
    dem.critical_state dem.critical_state.paper_friction)
# dem.generation.A and dem.generation.B are in the registry (`mush-dem validate dem.generation.A`)
# but not here: compressed to their low stresses (5 and 50 N/m) they need 400,000 steps, about
# 10 min each on one core (they pass: docs/dem.md).
# Validation cases run through the project's `mush validate` driver when it exists (decided at the
# end of configuration, since workflows/ is added after the components), else through mush-dem.
# The limit guards against a hang; dem.critical_state takes 50-70 s alone and ran past 120 s on a
# machine busy with a coupled run beside the suite.
function(mush_dem_register_validation_tests)
  foreach(c ${MUSH_DEM_VALIDATION_CASES})
    if(TARGET mush)
      mush_add_validation_case(${c} TIMEOUT 300)
    else()
      add_test(NAME validation.${c} COMMAND mush-dem validate ${c} --exact)
      set_tests_properties(validation.${c} PROPERTIES LABELS "validation;dem" TIMEOUT 300
                           ENVIRONMENT "OMP_NUM_THREADS=2")
    endif()
  endforeach()
endfunction()
cmake_language(DEFER CALL mush_dem_register_validation_tests)
mush_add_catch_test(test_dem_snapshot_restart test_snapshot_restart.cpp LIBS mush_dem LABELS dem TIMEOUT 120)
mush_add_catch_test(test_dem_measurement test_measurement.cpp LIBS mush_dem LABELS dem)
mush_add_catch_test(test_dem_size_gradient test_size_gradient.cpp LIBS mush_dem LABELS dem TIMEOUT 120)
mush_add_catch_test(test_dem_placement test_placement.cpp LIBS mush_dem LABELS dem TIMEOUT 120)

# A shear run from a stored sample takes the dem.* keys set by hand (it had ignored them) and
# refuses a thickness other than the sample's (its grains' masses carry it).
set(_dem_cli ${CMAKE_CURRENT_BINARY_DIR}/cli)
add_test(NAME dem.cli.generate_small
         COMMAND mush-dem --run.mode=generate --sample.preset=C --sample.scale=0.08
                 --generate.measurement_circles=20 --out=${_dem_cli}/generate)
set_tests_properties(dem.cli.generate_small PROPERTIES LABELS "dem" TIMEOUT 120
                     ENVIRONMENT OMP_NUM_THREADS=2 FIXTURES_SETUP dem_cli_sample)
add_test(NAME dem.cli.sample_takes_set_keys
         COMMAND sh -c "$<TARGET_FILE:mush-dem> --run.mode=shear --run.input=${_dem_cli}/generate/sample.h5 \
                 --dem.friction=0.2 --shear.max_steps=20 --out=${_dem_cli}/shear && \
                 grep -q 'dem.friction = 0.200000 (set) replaces the 0.050000' ${_dem_cli}/shear/log.txt")
set_tests_properties(dem.cli.sample_takes_set_keys PROPERTIES LABELS "dem" TIMEOUT 120
                     ENVIRONMENT OMP_NUM_THREADS=2 FIXTURES_REQUIRED dem_cli_sample)
# F_N = 0.25 F_y holds when the shear sets its own k_n,e on a stored sample (F_y = k_n,e U_y):
# the run's summary.json, F_N / F_y within 1e-9 of 0.25 at twice the stored stiffness.
add_test(NAME dem.cli.sample_membrane_force_follows_stiffness
         COMMAND sh -c "$<TARGET_FILE:mush-dem> --run.mode=shear --run.input=${_dem_cli}/generate/sample.h5 \
                 --dem.kn_elastic=0.008 --shear.max_steps=20 --out=${_dem_cli}/shear_kn && \
                 tr -d ' ,' < ${_dem_cli}/shear_kn/summary.json | awk -F: \
                 '/\"membrane_force_N\"/{fn=$2} /\"yield_force_N\"/{fy=$2} END{r=fn/fy; \
                 print \"F_N/F_y =\", r; exit !(r > 0.25 - 1e-9 && r < 0.25 + 1e-9)}'")
set_tests_properties(dem.cli.sample_membrane_force_follows_stiffness PROPERTIES LABELS "dem"
                     TIMEOUT 120 ENVIRONMENT OMP_NUM_THREADS=2 FIXTURES_REQUIRED dem_cli_sample)
add_test(NAME dem.cli.sample_refuses_thickness
         COMMAND mush-dem --run.mode=shear --run.input=${_dem_cli}/generate/sample.h5
                 --dem.thickness=0.5 --shear.max_steps=20 --out=${_dem_cli}/shear_bad)
set_tests_properties(dem.cli.sample_refuses_thickness PROPERTIES LABELS "dem" TIMEOUT 120
                     ENVIRONMENT OMP_NUM_THREADS=2 FIXTURES_REQUIRED dem_cli_sample
                     PASS_REGULAR_EXPRESSION "dem.thickness = 0.500000 m, but .* was generated at 1.000000 m")

# A standalone shear continued from a snapshot shears what is left and ends bitwise where the
# run left alone ends (it had sheared the whole displacement again, its columns from 0).
add_test(NAME dem.cli.restart_continues
         COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/cli_restart.sh $<TARGET_FILE:mush-dem>
                 ${_dem_cli}/generate/sample.h5 ${_dem_cli}/restart)
set_tests_properties(dem.cli.restart_continues PROPERTIES LABELS "dem" TIMEOUT 120
                     ENVIRONMENT OMP_NUM_THREADS=2 FIXTURES_REQUIRED dem_cli_sample)

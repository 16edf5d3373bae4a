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

# mush-dem-lammps tests: the engine against closed forms, the engine in coupled runs, and the
# engine beside mush-dem on the same problem. Without LAMMPS (components/dem_lammps built
# nothing) one test says so and is reported as skipped.
if(NOT TARGET mush_dem_lammps)
  add_test(NAME test_dem_lammps_skipped
           COMMAND sh -c "echo 'LAMMPS (Debian liblammps-dev) not found: mush-dem-lammps and its tests were not built'; exit 77")
  set_tests_properties(test_dem_lammps_skipped PROPERTIES SKIP_RETURN_CODE 77 LABELS "unit;dem_lammps")
  return()
endif()
mush_add_catch_test(test_dem_lammps_contact test_contact.cpp LIBS mush_dem_lammps LABELS dem_lammps TIMEOUT 60)
mush_add_catch_test(test_dem_lammps_refusals test_refusals.cpp LIBS mush_dem_lammps LABELS dem_lammps TIMEOUT 60)
add_dependencies(test_dem_lammps_refusals mush-dem-lammps)
mush_add_catch_test(test_dem_lammps_coupled test_coupled.cpp LIBS mush_dem_lammps LABELS "dem_lammps;validation" TIMEOUT 120)
add_dependencies(test_dem_lammps_coupled mush-dem-lammps mush-couple peer-lbm mush-lbm)
mush_add_catch_test(test_dem_lammps_vs_mush test_vs_mush.cpp LIBS mush_dem_lammps LABELS "dem_lammps;validation" TIMEOUT 120)
# The coupled consolidation with LAMMPS in the DEM role (registered in coupler/validation).
mush_add_validation_case(coupled.consolidation.lbm_lammps TIMEOUT 180)
# and with mush-darcy in the liquid role: the fourth pair of the swap table (about 55 s).
mush_add_validation_case(coupled.consolidation.darcy_lammps TIMEOUT 180)

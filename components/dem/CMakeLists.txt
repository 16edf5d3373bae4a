# components/dem: the grain model (library mush_dem), its validation cases (mush_dem_validation)
# and the thin executable mush-dem. See docs/dem.md.
add_library(mush_dem
  body/clump_geometry.cpp
  contact/normal_elastic_plastic.cpp
  contact/parallel_bond.cpp
  contact/neighbour_search.cpp
  walls/servo.cpp
  simulation.cpp
  generate/ellipse_template.cpp
  generate/sample.cpp
  generate/disk_column.cpp
  generate/column_options.cpp
  measure/measurement_circle.cpp
  io/snapshot.cpp
  walls/push_plate.cpp
  membrane/membrane_constraint.cpp
  integrate/central_difference.cpp
)
target_include_directories(mush_dem PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(mush_dem PUBLIC mush_exchange Eigen3::Eigen OpenMP::OpenMP_CXX GSL::gsl)

add_library(mush_dem_validation
  validation/register.cpp
  validation/normal_impact.cpp
  validation/plastic_cycle.cpp
  validation/oblique_impact.cpp
  validation/rolling_decay.cpp
  validation/clump_mass.cpp
  validation/energy.cpp
  validation/generation.cpp
  validation/critical_state.cpp
)
target_link_libraries(mush_dem_validation PUBLIC mush_dem)

add_executable(mush-dem app/main.cpp app/validate_command.cpp app/config.cpp app/run_command.cpp
  app/column_command.cpp app/free_disk_command.cpp)
target_link_libraries(mush-dem PRIVATE mush_dem mush_dem_validation mush_dem_coupling)

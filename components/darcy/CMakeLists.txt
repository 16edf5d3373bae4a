# components/darcy: mush-darcy, a continuum (Darcy) liquid that plays the LBM role on the LBM's
# lattice and schema. Library mush_darcy (links mush_exchange, Eigen, GSL; nothing LBM or DEM),
# its coupled-mode loop, validation cases and the thin executable. See docs/darcy.md.
add_library(mush_darcy
  darcy/permeability.cpp
  darcy/solver.cpp
  darcy/pressure_system.cpp
  darcy/checkpoint.cpp
)
target_include_directories(mush_darcy PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}) # "darcy/solver.hpp"
target_link_libraries(mush_darcy PUBLIC mush_exchange Eigen3::Eigen GSL::gsl OpenMP::OpenMP_CXX)
target_compile_definitions(mush_darcy PUBLIC
  MUSH_DARCY_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data")
target_sources(mush_darcy PRIVATE darcy/disk_fraction.cpp)

add_library(mush_darcy_coupling coupling/coupled_mode.cpp)
target_include_directories(mush_darcy_coupling PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(mush_darcy_coupling PUBLIC mush_darcy mush_exchange)

add_library(mush_darcy_validation
  validation/register.cpp
  validation/column.cpp
  validation/pressure_diffusion.cpp
  validation/moving_pack.cpp
  validation/permeability.cpp
  validation/hele_shaw.cpp
)
target_link_libraries(mush_darcy_validation PUBLIC mush_darcy)

add_executable(mush-darcy app/main.cpp app/run.cpp app/options.cpp app/output.cpp)
target_include_directories(mush-darcy PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(mush-darcy PRIVATE mush_darcy_validation mush_darcy_coupling)

# The darcy.* cases run through mush-darcy itself (ctest label validation).
foreach(case column pressure_diffusion moving_pack permeability hele_shaw)
  add_test(NAME validation.darcy.${case} COMMAND mush-darcy validate darcy.${case} --exact)
  set_tests_properties(validation.darcy.${case} PROPERTIES LABELS validation TIMEOUT 120
                       ENVIRONMENT "OMP_NUM_THREADS=2")
endforeach()

# components/lbm: the liquid (D2Q9 LBM with partially saturated cells), its validation cases and the
# thin executable mush-lbm. See docs/lbm.md.
add_library(mush_lbm
  lbm/units.cpp
  lbm/solver.cpp
  lbm/checkpoint.cpp
  lbm/geometry/disk.cpp
)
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
)
target_link_libraries(mush_lbm_validation PUBLIC mush_lbm)


add_executable(mush-lbm app/main.cpp app/standalone.cpp app/output.cpp)
target_include_directories(mush-lbm PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(mush-lbm PRIVATE mush_lbm_validation)

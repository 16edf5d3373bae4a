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
)
target_link_libraries(mush_lbm_validation PUBLIC mush_lbm)


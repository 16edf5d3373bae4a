# The coupler: mapping grains <-> lattice, supervising component processes, the coupling loop.
add_library(mush_coupler
  circle_cell_area.cpp
  mapping.cpp
  process.cpp
  ini_split.cpp
  coupled_run.cpp
  replay.cpp
  message_file.cpp
  omp_wait.cpp
)
target_include_directories(mush_coupler PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(mush_coupler PUBLIC mush_exchange OpenMP::OpenMP_CXX)

add_executable(mush-couple main.cpp)
target_link_libraries(mush-couple PRIVATE mush_coupler)

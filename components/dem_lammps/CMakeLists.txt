# components/dem_lammps: the DEM role played by LAMMPS through its C library interface
# (Debian's liblammps-dev). Library mush_dem_lammps (the engine), executable mush-dem-lammps.
# Without LAMMPS the folder adds nothing and says so: the rest of the build is unaffected.
# See docs/dem-lammps.md.
#
# The library and its C header are looked up directly, not through Debian's LAMMPSConfig.cmake:
# that file also imports the `lmp` executable of the separate `lammps` package and stops the
# whole configure with a fatal error when it is absent (liblammps-dev alone, as
# scripts/install-deps.sh installs it with --no-install-recommends). The properties below are
# the ones LAMMPSConfig gives LAMMPS::lammps (LAMMPS_SMALLBIG, include/lammps); mush uses the
# no-MPI entry points of library.h, so MPI is not linked.
find_path(MUSH_LAMMPS_INCLUDE_DIR library.h PATH_SUFFIXES lammps NO_CACHE)
find_library(MUSH_LAMMPS_LIBRARY NAMES lammps NO_CACHE)
if(NOT MUSH_LAMMPS_INCLUDE_DIR OR NOT MUSH_LAMMPS_LIBRARY)
  message(STATUS "mush-dem-lammps: LAMMPS (liblammps-dev) not found, not built")
  return()
endif()
add_library(LAMMPS::lammps SHARED IMPORTED)
get_filename_component(_mush_lammps_prefix "${MUSH_LAMMPS_INCLUDE_DIR}" DIRECTORY)
set_target_properties(LAMMPS::lammps PROPERTIES
  IMPORTED_LOCATION "${MUSH_LAMMPS_LIBRARY}"
  INTERFACE_COMPILE_DEFINITIONS "LAMMPS_SMALLBIG"
  INTERFACE_INCLUDE_DIRECTORIES "${MUSH_LAMMPS_INCLUDE_DIR};${_mush_lammps_prefix}")
message(STATUS "mush-dem-lammps: LAMMPS found (${MUSH_LAMMPS_LIBRARY})")

add_library(mush_dem_lammps
  engine/lammps_instance.cpp
  engine/disk_problem.cpp
  engine/contact_commands.cpp
  engine/wall_regions.cpp
  engine/engine.cpp
  engine/mirror.cpp
  coupling/coupled_mode.cpp
)
target_include_directories(mush_dem_lammps PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
# mush_dem for its sample/snapshot format (read_snapshot, write_snapshot, XDMF) and push plate.
target_link_libraries(mush_dem_lammps PUBLIC mush_dem mush_exchange LAMMPS::lammps)

add_executable(mush-dem-lammps app/main.cpp app/options.cpp app/run_command.cpp
  app/column_command.cpp)
target_link_libraries(mush-dem-lammps PRIVATE mush_dem_lammps)

# DEM speed: particle-timesteps per second on a dense pack of ~8000 two-circle grains (15,690
# circles), 2 threads against 1 thread in the same run, and the same circles as a disk pack with
# the linear law in mush and, when LAMMPS (liblammps-dev) is found, in LAMMPS with
# gran/hooke/history on one rank (components/dem_lammps's LammpsInstance). Without LAMMPS the
# bench builds and runs the mush parts only.
add_executable(bench_dem_pack bench_dem_pack.cpp disk_pack.cpp pack_figures.cpp)
target_include_directories(bench_dem_pack PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(bench_dem_pack PRIVATE mush_dem)
if(TARGET mush_dem_lammps)
  target_sources(bench_dem_pack PRIVATE lammps_disk_run.cpp)
  target_link_libraries(bench_dem_pack PRIVATE mush_dem_lammps)
  target_compile_definitions(bench_dem_pack PRIVATE MUSH_BENCH_WITH_LAMMPS=1)
endif()

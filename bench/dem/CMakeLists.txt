# DEM speed: particle-timesteps per second on a dense pack of ~8000 two-circle grains, on 2
# threads against 1 thread in the same run (and LAMMPS gran/hooke/history when installed).
add_executable(bench_dem_pack bench_dem_pack.cpp)
target_link_libraries(bench_dem_pack PRIVATE mush_dem)

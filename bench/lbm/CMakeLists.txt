# MLUPS of the PSM kernel on a 1000 x 1000 partially saturated lattice and, in the same run, the
# machine's STREAM-style triad bandwidth: bytes per node update and roofline fraction.
add_executable(bench_lbm bench_lbm.cpp)
target_link_libraries(bench_lbm PRIVATE mush_lbm)

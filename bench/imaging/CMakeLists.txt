# Imaging speed goals: DIC of a 2048x2048 pair at subset 165, step 41 (< 2 s on 2 threads) and XIP
# of one 2048x2048 frame (< 1 s). Plain timed executable; run it under the CPU lock:
#   OMP_NUM_THREADS=2 build/release/bin/bench_imaging
add_executable(bench_imaging bench_imaging.cpp)
target_link_libraries(bench_imaging PRIVATE mush_analysis)

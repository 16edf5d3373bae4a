# bench/coupled: run.sh times a paper-size coupled case end to end; bench_mapping times the
# coupler's mapping alone on a step recorded from it.
add_executable(bench_mapping bench_mapping.cpp)
target_link_libraries(bench_mapping PRIVATE mush_coupler)

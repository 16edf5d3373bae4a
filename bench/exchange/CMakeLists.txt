add_executable(bench_exchange bench_exchange.cpp ${CMAKE_SOURCE_DIR}/tests/exchange/fill.cpp)
target_include_directories(bench_exchange PRIVATE ${CMAKE_SOURCE_DIR}/tests/exchange)
target_link_libraries(bench_exchange PRIVATE mush_exchange)

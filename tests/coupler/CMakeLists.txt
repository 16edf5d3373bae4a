add_executable(peer-dem peer_dem.cpp)
target_link_libraries(peer-dem PRIVATE mush_exchange)
add_executable(peer-lbm peer_lbm.cpp)
target_link_libraries(peer-lbm PRIVATE mush_exchange)

mush_add_catch_test(test_mapping test_mapping.cpp ${CMAKE_SOURCE_DIR}/tests/exchange/fill.cpp LIBS mush_coupler)
target_include_directories(test_mapping PRIVATE ${CMAKE_SOURCE_DIR}/tests/exchange)
mush_add_catch_test(test_coupler_processes test_coupler_processes.cpp LIBS mush_coupler LABELS faults)
add_dependencies(test_coupler_processes peer-dem peer-lbm mush-couple)

mush_add_catch_test(test_driver test_driver.cpp LIBS nlohmann_json::nlohmann_json)
add_dependencies(test_driver mush)
target_compile_definitions(test_driver PRIVATE MUSH_WORKFLOWS="${CMAKE_SOURCE_DIR}/workflows")

mush_add_catch_test(test_driver test_driver.cpp LIBS nlohmann_json::nlohmann_json)
add_dependencies(test_driver mush)
target_compile_definitions(test_driver PRIVATE MUSH_WORKFLOWS="${CMAKE_SOURCE_DIR}/workflows")

# The paper's four cases end to end at a reduced scale: one ctest test per case (label paper).
add_executable(test_paper_cases test_paper_cases.cpp)
target_link_libraries(test_paper_cases PRIVATE mush_catch_main nlohmann_json::nlohmann_json)
target_compile_definitions(test_paper_cases PRIVATE MUSH_WORKFLOWS="${CMAKE_SOURCE_DIR}/workflows")
add_dependencies(test_paper_cases mush mush-dem mush-lbm mush-darcy mush-couple mush-analyze)
foreach(c A B C D D_moving_rim C_darcy)
  add_test(NAME paper.${c} COMMAND test_paper_cases "[${c}]")
  set_tests_properties(paper.${c} PROPERTIES LABELS "paper" TIMEOUT 600
                       ENVIRONMENT "OMP_NUM_THREADS=2;MUSH_SOURCE_DIR=${CMAKE_SOURCE_DIR}")
endforeach()

# The calibration workflow: its root search (calibration_search.cpp, compiled in) and the
# driver end to end on paper case C's generation at scale 0.25 (about 30 s).
mush_add_catch_test(test_calibration test_calibration.cpp
                    ${CMAKE_SOURCE_DIR}/workflows/driver/calibration_search.cpp
                    LIBS mush_exchange GSL::gsl nlohmann_json::nlohmann_json LABELS workflows
                    TIMEOUT 300)
add_dependencies(test_calibration mush mush-dem)
target_compile_definitions(test_calibration PRIVATE MUSH_WORKFLOWS="${CMAKE_SOURCE_DIR}/workflows")

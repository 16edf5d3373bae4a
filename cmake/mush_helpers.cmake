# Helpers shared by every component's CMakeLists.

# mush_add_catch_test(NAME src... [LIBS lib...] [LABELS l...])
# One Catch2 executable per behaviour, registered with ctest under its own name.
function(mush_add_catch_test name)
  cmake_parse_arguments(T "" "TIMEOUT" "LIBS;LABELS" ${ARGN})
  add_executable(${name} ${T_UNPARSED_ARGUMENTS})
  target_link_libraries(${name} PRIVATE mush_catch_main ${T_LIBS})
  add_test(NAME ${name} COMMAND ${name})
  if(NOT T_TIMEOUT)
    set(T_TIMEOUT 300)
  endif()
  set_tests_properties(${name} PROPERTIES LABELS "unit;${T_LABELS}" TIMEOUT ${T_TIMEOUT}
                       ENVIRONMENT "OMP_NUM_THREADS=2;MUSH_SOURCE_DIR=${CMAKE_SOURCE_DIR}")
endfunction()

# mush_add_validation_case(NAME [TIMEOUT s])
# Registers `mush validate NAME` with ctest (label `validation`). The case itself is
# registered in C++ through mush::validation::Registry.
function(mush_add_validation_case name)
  cmake_parse_arguments(V "" "TIMEOUT" "" ${ARGN})
  if(NOT V_TIMEOUT)
    set(V_TIMEOUT 120)
  endif()
  add_test(NAME validation.${name} COMMAND mush validate ${name} --exact)
  set_tests_properties(validation.${name} PROPERTIES LABELS validation TIMEOUT ${V_TIMEOUT}
                       ENVIRONMENT "OMP_NUM_THREADS=2;MUSH_SOURCE_DIR=${CMAKE_SOURCE_DIR}")
endfunction()

# mush_mark_known_short(TEST "why")
# A validation case that runs and reports but misses its reference (stated in docs and the
# session note). `./mush.sh test` runs it after the gating tests and prints its result without
# failing the suite on it; `ctest -L known_short` runs these alone.
function(mush_mark_known_short test why)
  get_test_property(${test} LABELS labels)
  set_tests_properties(${test} PROPERTIES LABELS "${labels};known_short")
  message(STATUS "known short (reported, not gating): ${test}: ${why}")
endfunction()

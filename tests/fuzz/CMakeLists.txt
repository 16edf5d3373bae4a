# libFuzzer harnesses over mush's readers of outside input (INI, exchange buffers, DEM snapshots,
# LBM checkpoints, TIFF images). Built only with clang and -DMUSH_FUZZ=ON; the libraries they
# call must be instrumented too, so configure a separate tree:
#
#   CC=clang CXX=clang++ cmake -B build/fuzz -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
#       -DMUSH_FUZZ=ON -DMUSH_SANITIZE=ON -DCMAKE_CXX_FLAGS=-fsanitize=fuzzer-no-link
#   cmake --build build/fuzz --target mush_fuzzers
#   build/fuzz/bin/fuzz_ini -max_total_time=20 tests/corpus/ini     (and so on, see docs/reliability.md)
# or all of it, bounded (what ./mush.sh test runs): tests/fuzz/run.sh
#
# The replay of the checked-in corpus (tests/corpus) through the normal build is in
# tests/faults (faults.corpus.*), so the gcc build exercises every input without libFuzzer.
option(MUSH_FUZZ "Build the libFuzzer harnesses (clang only)" OFF)
if(NOT MUSH_FUZZ)
  return()
endif()
if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(WARNING "MUSH_FUZZ needs clang (libFuzzer); the fuzz harnesses are not built")
  return()
endif()

add_custom_target(mush_fuzzers)
function(mush_add_fuzzer name src)
  add_executable(${name} ${src})
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(${name} PRIVATE ${ARGN})
  target_compile_options(${name} PRIVATE -fsanitize=fuzzer,address,undefined)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer,address,undefined)
  add_dependencies(mush_fuzzers ${name})
endfunction()

mush_add_fuzzer(fuzz_ini fuzz_ini.cpp mush_dem)
target_sources(fuzz_ini PRIVATE ${CMAKE_SOURCE_DIR}/components/dem/app/config.cpp)
target_include_directories(fuzz_ini PRIVATE ${CMAKE_SOURCE_DIR}/components/dem)
mush_add_fuzzer(fuzz_message fuzz_message.cpp mush_exchange)
mush_add_fuzzer(fuzz_snapshot fuzz_snapshot.cpp mush_dem)
mush_add_fuzzer(fuzz_lbm_checkpoint fuzz_lbm_checkpoint.cpp mush_lbm)
mush_add_fuzzer(fuzz_tiff fuzz_tiff.cpp mush_analysis)

# Structure-aware: the input is a list of edits to a good file (h5_edits.hpp), so the files stay
# well-formed HDF5 and what is fuzzed is mush's validation, not libhdf5's parser.
function(mush_add_edit_fuzzer name src)
  mush_add_fuzzer(${name} ${src} ${ARGN})
  target_sources(${name} PRIVATE h5_edits.cpp)
  target_compile_definitions(${name} PRIVATE MUSH_FUZZ_BASE_DIR="${CMAKE_CURRENT_SOURCE_DIR}/base")
endfunction()
mush_add_edit_fuzzer(fuzz_snapshot_edits fuzz_snapshot_edits.cpp mush_dem)
mush_add_edit_fuzzer(fuzz_lbm_checkpoint_edits fuzz_lbm_checkpoint_edits.cpp mush_lbm)
mush_add_edit_fuzzer(fuzz_message_edits fuzz_message_edits.cpp mush_coupler)
target_include_directories(fuzz_message_edits PRIVATE ${CMAKE_SOURCE_DIR}/coupler/couple)

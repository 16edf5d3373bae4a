# The `mush` driver: runs workflow INI files, the validation cases and exchange utilities.
add_executable(mush
  driver/main.cpp
  driver/cmd_validate.cpp
  driver/cmd_run.cpp
  driver/cmd_exchange.cpp
  driver/cmd_diagnose.cpp
  driver/workflow_file.cpp
  driver/staged_run.cpp
  driver/child_process.cpp
  driver/calibration.cpp
  driver/calibration_search.cpp
)
target_link_libraries(mush PRIVATE mush_exchange mush_coupler GSL::gsl) # mush_coupler: the INI split; GSL: the calibration's root search
target_compile_definitions(mush PRIVATE
  MUSH_WORKFLOWS_DIR="${CMAKE_CURRENT_SOURCE_DIR}"
  MUSH_BIN_DIR="${CMAKE_RUNTIME_OUTPUT_DIRECTORY}")
if(TARGET mush_diagnose) # `mush diagnose` (components/diagnose)
  target_link_libraries(mush PRIVATE mush_diagnose)
  target_compile_definitions(mush PRIVATE MUSH_HAVE_DIAGNOSE=1)
endif()
# Each component contributes its validation cases through one library and one call.
foreach(comp dem lbm analysis coupled diagnose darcy)
  if(TARGET mush_${comp}_validation)
    target_link_libraries(mush PRIVATE mush_${comp}_validation)
    string(TOUPPER ${comp} COMP)
    target_compile_definitions(mush PRIVATE MUSH_HAVE_${COMP}_VALIDATION=1)
  endif()
endforeach()

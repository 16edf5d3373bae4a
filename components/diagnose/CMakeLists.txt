# components/diagnose: the measured-data loop (`mush diagnose`): the model interface, the loop
# (fit, residual against the noise floor, attribution to candidate effects, add, refit, report)
# and the model adapters (imaging: step wedges). Validation case diagnose.stepwedge on the real
# step-wedge radiographs in ../shared/data/stepwedge.
add_library(mush_diagnose
  diagnose/attribution.cpp
  diagnose/command.cpp
  diagnose/drop_test.cpp
  diagnose/experiment.cpp
  diagnose/experiment_kinds.cpp
  diagnose/fit.cpp
  diagnose/loop.cpp
  diagnose/model.cpp
  diagnose/report.cpp
  diagnose/residual.cpp
  grain_liquid/effects.cpp
  grain_liquid/grain_liquid_model.cpp
  grain_liquid/job_pool.cpp
  grain_liquid/member.cpp
  grain_liquid/setup.cpp
  grain_liquid/synth_experiment.cpp
  imaging/black_body_background.cpp
  imaging/effects/beam_hardening.cpp
  imaging/effects/detector_offset.cpp
  imaging/effects/dose_drift.cpp
  imaging/effects/effects.cpp
  imaging/effects/scattered_background.cpp
  imaging/step_detection.cpp
  imaging/stepwedge_experiment.cpp
  imaging/stepwedge_model.cpp
)
target_include_directories(mush_diagnose PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(mush_diagnose PUBLIC mush_analysis mush_exchange Eigen3::Eigen GSL::gsl
                      Boost::program_options nlohmann_json::nlohmann_json)
target_compile_definitions(mush_diagnose PRIVATE
  MUSH_DIAGNOSE_DATA_DIR="${CMAKE_SOURCE_DIR}/../shared/data"
  MUSH_GRAIN_LIQUID_BIN_DIR="$<TARGET_FILE_DIR:mush-dem>"
  MUSH_GRAIN_LIQUID_WORKFLOW="${CMAKE_SOURCE_DIR}/workflows/experiments/grain_liquid/member.ini")
target_link_libraries(mush_diagnose PUBLIC OpenMP::OpenMP_CXX Threads::Threads)

add_library(mush_diagnose_validation
  validation/register.cpp
  validation/stepwedge.cpp
)
target_link_libraries(mush_diagnose_validation PUBLIC mush_diagnose)
target_compile_definitions(mush_diagnose_validation PRIVATE
  MUSH_WORKFLOWS_EXPERIMENTS_DIR="${CMAKE_SOURCE_DIR}/workflows/experiments")
mush_add_validation_case(diagnose.stepwedge TIMEOUT 120)

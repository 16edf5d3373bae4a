# components/analysis: imaging (TIFF/HDF5 stacks, normalisation, radiograph synthesis, X-ray
# intensity processing, DIC, profiles), its validation cases and the `mush-analyze` executable.
# mush_analysis links mush_exchange only: DEM states arrive as HDF5 snapshots. The paper analysis
# (paper/, library mush_analysis_paper) also links mush_dem: it reads DEM states through mush_dem's
# snapshot reader (components/dem/io/snapshot.hpp) and measures them with its measurement circles
# (measure/measurement_circle.hpp: Love-Weber stress, exact packing fraction), so the schema and
# that code live in one place. Never LBM code: LBM fields are read with coupler/common/h5io.
add_library(mush_analysis
  dic/bspline_image.cpp
  dic/correlate.cpp
  dic/dic_field.cpp
  dic/sequence.cpp
  dic/strain.cpp
  dic/subset_correlator.cpp
  experiment/drift_registration.cpp
  experiment/radiograph_experiment.cpp
  image/filters.cpp
  image/hdf5_stack.cpp
  normalize/normalize.cpp
  profiles/displacement_profile.cpp
  profiles/grain_strain.cpp
  profiles/roi_profile.cpp
  synth/detector.cpp
  synth/fiducials.cpp
  synth/grain_state.cpp
  synth/radiograph.cpp
  synth/rasterize.cpp
  synth/speckle.cpp
  xip/rolling_ball.cpp
  xip/scattered_interpolation.cpp
  xip/xip.cpp
  tiff/tiff_io.cpp
)
target_include_directories(mush_analysis PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(mush_analysis PUBLIC mush_exchange Eigen3::Eigen GSL::gsl TIFF::TIFF
                      OpenMP::OpenMP_CXX)

# The paper analysis (`mush-analyze paper`, `paper-compare`; docs/analysis-paper.md).
add_library(mush_analysis_paper
  paper/assembly_area.cpp
  paper/critical_state_fit.cpp
  paper/dem_state.cpp
  paper/force_balance.cpp
  paper/liquid_field.cpp
  paper/paper_analysis.cpp
  paper/paper_compare.cpp
  paper/paper_report.cpp
  paper/plate_softening.cpp
  paper/run_inputs.cpp
)
target_link_libraries(mush_analysis_paper PUBLIC mush_analysis mush_dem GSL::gsl OpenMP::OpenMP_CXX)

# Validation cases (`mush validate imaging.*`, also `mush-analyze validate`).
add_library(mush_analysis_validation
  validation/data_dir.cpp
  validation/dic_sample14.cpp
  validation/dic_sample5.cpp
  validation/register.cpp
  validation/rolling_ball.cpp
  validation/xip_roundtrip.cpp
)
target_link_libraries(mush_analysis_validation PUBLIC mush_analysis)
target_compile_definitions(mush_analysis_validation PRIVATE
  MUSH_ANALYSIS_DATA_DIR="${CMAKE_SOURCE_DIR}/../shared/data")
foreach(case dic_sample5 dic_sample14 rolling_ball xip_roundtrip)
  mush_add_validation_case(imaging.${case} TIMEOUT 120)
endforeach()

add_executable(mush-analyze
  cli/commands.cpp
  cli/dic_command.cpp
  cli/experiment_command.cpp
  cli/main.cpp
  cli/paper_command.cpp
  cli/paper_compare_command.cpp
  cli/plot.cpp
  cli/profile_command.cpp
  cli/subcommand.cpp
  cli/synth_command.cpp
  cli/validate_command.cpp
  cli/xip_command.cpp
)
target_link_libraries(mush-analyze PRIVATE mush_analysis mush_analysis_paper mush_analysis_validation)

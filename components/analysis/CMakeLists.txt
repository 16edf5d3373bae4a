# components/analysis: imaging (TIFF/HDF5 stacks, normalisation, radiograph synthesis, X-ray
# intensity processing, DIC, profiles), its validation cases and the `mush-analyze` executable.
# Links mush_exchange only (never DEM or LBM code): DEM states arrive as HDF5 snapshots.
add_library(mush_analysis
  image/filters.cpp
  image/hdf5_stack.cpp
  tiff/tiff_io.cpp
)
target_include_directories(mush_analysis PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(mush_analysis PUBLIC mush_exchange Eigen3::Eigen GSL::gsl TIFF::TIFF
                      OpenMP::OpenMP_CXX)

# The exchange library: the only mush library that DEM and LBM both link. It holds the exchange
# schema and shared-memory channels (exchange/) and the conventions every executable shares
# (common/: options, run directory, HDF5 + XDMF output, progress, validation registry).
add_library(mush_exchange
  common/error.cpp
  common/options.cpp
  common/run_directory.cpp
  common/progress.cpp
  common/h5io.cpp
  common/xdmf.cpp
  common/validation.cpp
  common/ini_text.cpp
  common/text.cpp
  common/plot.cpp
  exchange/schema.cpp
  exchange/message.cpp
  exchange/checksum.cpp
  exchange/channel.cpp
  exchange/endpoint.cpp
  exchange/fault_injection.cpp
  exchange/value_check.cpp
)
target_include_directories(mush_exchange PUBLIC
  ${CMAKE_CURRENT_SOURCE_DIR}            # "common/options.hpp", "exchange/channel.hpp"
  ${CMAKE_BINARY_DIR}/generated)         # "mush/version.hpp"
target_link_libraries(mush_exchange PUBLIC
  ${HDF5_C_LIBRARIES} ${HDF5_HL_LIBRARIES} Boost::program_options nlohmann_json::nlohmann_json
  Threads::Threads rt)
target_include_directories(mush_exchange SYSTEM PUBLIC ${HDF5_INCLUDE_DIRS})
target_compile_definitions(mush_exchange PUBLIC ${HDF5_DEFINITIONS})

if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/couple/CMakeLists.txt)
  add_subdirectory(couple)
endif()

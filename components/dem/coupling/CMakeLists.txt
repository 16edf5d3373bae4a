# The DEM's coupled mode: the loop that lets mush-dem play the DEM role under mush-couple.
add_library(mush_dem_coupling coupled_mode.cpp)
target_include_directories(mush_dem_coupling PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(mush_dem_coupling PUBLIC mush_dem mush_exchange)

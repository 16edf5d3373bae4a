# The LBM's coupled mode: the loop that lets mush-lbm play the LBM role under mush-couple.
add_library(mush_lbm_coupling coupled_mode.cpp)
target_include_directories(mush_lbm_coupling PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(mush_lbm_coupling PUBLIC mush_lbm mush_exchange)

# scara_plant: thin DDS node around scara::plant_core.
add_library(scara_plant_node plant_node.cpp conversions.cpp)
target_include_directories(scara_plant_node PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(scara_plant_node PUBLIC scara::period_core scara::scenario scara::dds_common
                                              scara::run_figures_msg scara::msgs_fastdds)
scara_set_warnings(scara_plant_node)

add_executable(scara_plant main.cpp)
target_link_libraries(scara_plant PRIVATE scara_plant_node scara::monitor_report CLI11::CLI11 spdlog::spdlog)
scara_set_warnings(scara_plant)

# scara_monitor: thin DDS node around scara::monitor_core and the report writer.
add_library(scara_monitor_node monitor_node.cpp conversions.cpp)
target_include_directories(scara_monitor_node PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(scara_monitor_node PUBLIC scara::monitor_core scara::monitor_report scara::scenario
                                                scara::dds_common scara::run_figures_msg scara::msgs_fastdds)
scara_set_warnings(scara_monitor_node)

add_executable(scara_monitor main.cpp)
target_link_libraries(scara_monitor PRIVATE scara_monitor_node scara::provenance CLI11::CLI11 spdlog::spdlog)
scara_set_warnings(scara_monitor)

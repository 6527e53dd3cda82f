# scara_controller: thin DDS node around scara::controller_core.
add_library(scara_controller_node controller_node.cpp conversions.cpp)
target_include_directories(scara_controller_node PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(scara_controller_node PUBLIC scara::controller_runner scara::scenario scara::dds_common
                                                   scara::msgs_fastdds)
scara_set_warnings(scara_controller_node)

add_executable(scara_controller main.cpp)
target_link_libraries(scara_controller PRIVATE scara_controller_node CLI11::CLI11 spdlog::spdlog)
scara_set_warnings(scara_controller)

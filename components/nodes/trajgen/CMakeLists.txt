# scara_trajgen: thin DDS node around scara::trajgen_core.
add_library(scara_trajgen_node trajgen_node.cpp conversions.cpp)
target_include_directories(scara_trajgen_node PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(scara_trajgen_node PUBLIC scara::trajgen_core scara::scenario scara::dds_common
                                                scara::msgs_fastdds)
scara_set_warnings(scara_trajgen_node)

add_executable(scara_trajgen main.cpp)
target_link_libraries(scara_trajgen PRIVATE scara_trajgen_node CLI11::CLI11 spdlog::spdlog)
scara_set_warnings(scara_trajgen)

# The Fast DDS part of the nodes: the participant from the XML profile and its endpoints, matched
# counts, the placement of Fast DDS's own threads. On top of the vendor-neutral node runtime
# (components/nodes/node_runtime). Links Fast DDS; no core does.
find_package(fastrtps REQUIRED)
add_library(scara_dds_common src/participant.cpp src/sender_threads.cpp)
add_library(scara::dds_common ALIAS scara_dds_common)
target_include_directories(scara_dds_common PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(scara_dds_common PUBLIC fastrtps scara::node_runtime PRIVATE ${CMAKE_DL_LIBS} spdlog::spdlog)
scara_set_warnings(scara_dds_common)

# The one Metrics <-> loop::RunFigures conversion, shared by the plant (writes) and the monitor (reads).
add_library(scara_run_figures_msg src/run_figures_msg.cpp)
add_library(scara::run_figures_msg ALIAS scara_run_figures_msg)
target_include_directories(scara_run_figures_msg PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(scara_run_figures_msg PUBLIC scara::loop_core scara::msgs_fastdds)
scara_set_warnings(scara_run_figures_msg)

# The vendor-neutral runtime every node is built on, whatever its DDS: the node skeleton
# (configure → activate → run → stop, the shared options), deploy/dds/topics.yaml, the monotonic
# clock, absolute sleeps and futex waits, stop signals and the bounded shutdown, the optional RT
# hygiene. No DDS: the Fast DDS nodes (scara::dds_common) and the Cyclone controller and observer
# both link it.
add_library(scara_node_runtime src/config.cpp src/clock.cpp src/signals.cpp src/realtime.cpp src/node_main.cpp)
add_library(scara::node_runtime ALIAS scara_node_runtime)
target_include_directories(scara_node_runtime PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(scara_node_runtime PUBLIC scara::scenario scara::loop_core CLI11::CLI11 PRIVATE yaml-cpp
                                         spdlog::spdlog)
scara_set_warnings(scara_node_runtime)

# Shared DDS plumbing of the nodes: participant from the XML profile, deploy/dds/topics.yaml,
# monotonic clock and futex waits, signals, optional RT hygiene. Links Fast DDS; no core does.
find_package(fastrtps REQUIRED)
add_library(scara_dds_common src/config.cpp src/clock.cpp src/participant.cpp src/signals.cpp src/realtime.cpp
                             src/node_main.cpp src/sender_threads.cpp)
add_library(scara::dds_common ALIAS scara_dds_common)
target_include_directories(scara_dds_common PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(scara_dds_common PUBLIC fastrtps scara::scenario scara::loop_core CLI11::CLI11 PRIVATE yaml-cpp ${CMAKE_DL_LIBS}
                                        spdlog::spdlog)
scara_set_warnings(scara_dds_common)

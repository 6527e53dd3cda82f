# The distributed loop's tests (label dds). Each test uses its own DDS domain id (21..81).
if(NOT TARGET scara_plant)
  return()
endif()

add_executable(scara_rogue_commander rogue_commander.cpp)
target_link_libraries(scara_rogue_commander PRIVATE scara::dds_common scara::msgs_fastdds CLI11::CLI11 spdlog::spdlog)
scara_set_warnings(scara_rogue_commander)

# As scara_add_test, plus RUN_SERIAL: these tests run four processes and a real-time loop each,
# and CI runs ctest -j2 on 2 cores; sharing the cores with another test would turn the realtime
# tests' miss counts into a measure of the neighbour.
add_executable(dds_loop_test dds_loop_test.cpp)
target_link_libraries(dds_loop_test PRIVATE nlohmann_json::nlohmann_json GTest::gtest GTest::gtest_main)
target_compile_definitions(dds_loop_test PRIVATE SCARA_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                                 SCARA_BINARY_DIR="${PROJECT_BINARY_DIR}")
scara_set_warnings(dds_loop_test)
gtest_discover_tests(dds_loop_test WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
                     PROPERTIES TIMEOUT 180 LABELS dds RUN_SERIAL TRUE DISCOVERY_TIMEOUT 30)
# The end-to-end tests run the binaries; build them first.
add_dependencies(dds_loop_test scara_plant scara_controller scara_trajgen scara_monitor scara_inproc
                 scara_rogue_commander)

# The monitor end to end (domains 140..149).
add_executable(dds_monitor_test monitor_test.cpp)
target_link_libraries(dds_monitor_test PRIVATE nlohmann_json::nlohmann_json GTest::gtest GTest::gtest_main)
target_compile_definitions(dds_monitor_test PRIVATE SCARA_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                                    SCARA_BINARY_DIR="${PROJECT_BINARY_DIR}")
scara_set_warnings(dds_monitor_test)
gtest_discover_tests(dds_monitor_test WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
                     PROPERTIES TIMEOUT 180 LABELS dds RUN_SERIAL TRUE DISCOVERY_TIMEOUT 30)
add_dependencies(dds_monitor_test scara_plant scara_controller scara_trajgen scara_monitor)

# Hot swap, failover and the launcher's supervision (docs/deployment.md); domains 110..119.
add_executable(deployment_test deployment_test.cpp)
target_link_libraries(deployment_test PRIVATE nlohmann_json::nlohmann_json GTest::gtest GTest::gtest_main)
target_compile_definitions(deployment_test PRIVATE SCARA_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                                   SCARA_BINARY_DIR="${PROJECT_BINARY_DIR}")
scara_set_warnings(deployment_test)
gtest_discover_tests(deployment_test WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
                     PROPERTIES TIMEOUT 240 LABELS dds RUN_SERIAL TRUE DISCOVERY_TIMEOUT 30)
add_dependencies(deployment_test scara_plant scara_controller scara_trajgen scara_monitor scara_inproc)

# Faults injected by period: lockstep over DDS equals in-process to the last bit (domains 90..94).
add_executable(lockstep_faults_test lockstep_faults_test.cpp)
target_link_libraries(lockstep_faults_test PRIVATE nlohmann_json::nlohmann_json GTest::gtest GTest::gtest_main)
target_compile_definitions(lockstep_faults_test PRIVATE SCARA_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                                        SCARA_BINARY_DIR="${PROJECT_BINARY_DIR}")
scara_set_warnings(lockstep_faults_test)
gtest_discover_tests(lockstep_faults_test WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
                     PROPERTIES TIMEOUT 300 LABELS dds RUN_SERIAL TRUE DISCOVERY_TIMEOUT 30)
add_dependencies(lockstep_faults_test scara_plant scara_controller scara_trajgen scara_monitor scara_inproc)

# The shutdown watchdog of every node (docs/deployment.md "Bounded shutdown"); no DDS traffic.
add_executable(shutdown_test shutdown_test.cpp)
target_link_libraries(shutdown_test PRIVATE scara::dds_common GTest::gtest GTest::gtest_main)
scara_set_warnings(shutdown_test)
gtest_discover_tests(shutdown_test WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
                     PROPERTIES TIMEOUT 60 LABELS dds DISCOVERY_TIMEOUT 30)

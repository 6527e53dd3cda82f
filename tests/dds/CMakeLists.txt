# The distributed loop's tests (label dds). Each test uses its own DDS domain id (21..81).
if(NOT TARGET scara_plant)
  return()
endif()

add_executable(scara_rogue_commander rogue_commander.cpp)
target_link_libraries(scara_rogue_commander PRIVATE scara::dds_common scara::msgs_fastdds CLI11::CLI11 spdlog::spdlog)
scara_set_warnings(scara_rogue_commander)

set(SCARA_NODES scara_plant scara_controller scara_trajgen scara_monitor)
set(SCARA_DDS_TEST_LIBS nlohmann_json::nlohmann_json)
# The loop end to end (domains 21..81).
scara_add_test(dds_loop_test SOURCES dds_loop_test.cpp LIBS ${SCARA_DDS_TEST_LIBS} LABELS dds TIMEOUT 180 SERIAL
               DEPENDS ${SCARA_NODES} scara_inproc scara_rogue_commander)
# The monitor end to end (domains 140..149).
scara_add_test(dds_monitor_test SOURCES monitor_test.cpp LIBS ${SCARA_DDS_TEST_LIBS} LABELS dds TIMEOUT 180 SERIAL
               DEPENDS ${SCARA_NODES})
# Hot swap, failover and the launcher's supervision (docs/deployment.md); domains 110..119.
scara_add_test(deployment_test SOURCES deployment_test.cpp LIBS ${SCARA_DDS_TEST_LIBS} LABELS dds TIMEOUT 240 SERIAL
               DEPENDS ${SCARA_NODES} scara_inproc)
# Faults injected by period: lockstep over DDS equals in-process to the last bit (domains 90..94).
scara_add_test(lockstep_faults_test SOURCES lockstep_faults_test.cpp LIBS ${SCARA_DDS_TEST_LIBS} scara::monitor_report LABELS dds
               TIMEOUT 300 SERIAL DEPENDS ${SCARA_NODES} scara_inproc)
# Best-effort state readers in lockstep: re-sent states, a lost state named (domains 171..173).
scara_add_test(lockstep_loss_test SOURCES lockstep_loss_test.cpp LIBS ${SCARA_DDS_TEST_LIBS} scara::monitor_report LABELS dds
               TIMEOUT 400 SERIAL DEPENDS ${SCARA_NODES} scara_inproc)
# Fast DDS's sender threads start below a real-time creator (docs/dds.md); domain 220.
scara_add_test(sender_threads_test SOURCES sender_threads_test.cpp LIBS scara::dds_common LABELS dds TIMEOUT 60)
# The shutdown watchdog of every node (docs/deployment.md "Bounded shutdown"); no DDS traffic.
scara_add_test(shutdown_test SOURCES shutdown_test.cpp LIBS scara::dds_common LABELS dds TIMEOUT 60)
# Hot swap as a first-class operation: scripted swaps at a fixed period, deploy/swap (domains 120..129).
scara_add_test(swap_test SOURCES swap_test.cpp LIBS ${SCARA_DDS_TEST_LIBS} LABELS dds TIMEOUT 300 SERIAL
               DEPENDS ${SCARA_NODES} scara_inproc)
# Bumpless under real timing: swaps, failovers and late answers in realtime (beside stress-ng too),
# lockstep equals in-process with the late fault (docs/deployment.md); domains 131..138.
scara_add_test(bumpless_test SOURCES bumpless_test.cpp LIBS ${SCARA_DDS_TEST_LIBS} scara::scenario LABELS dds TIMEOUT 300 SERIAL
               DEPENDS ${SCARA_NODES} scara_inproc)

# The fault campaign (label fault, docs/fault-campaign.md): processes killed and stopped during
# realtime runs, a rogue flooding the command topic, configuration files fuzzed key by key, an
# output folder read-only or full. DDS domains 150..179 only; every DDS test is RUN_SERIAL (a
# realtime loop must not share the 2 cores with another test). Processes are stopped by their own
# pid / process group, and each test checks that no process group of its run is left.
if(NOT TARGET scara_plant)
  return()
endif()

add_executable(scara_cpu_hog cpu_hog.cpp)  # load_test's forced schedule slip
scara_set_warnings(scara_cpu_hog)

function(scara_fault_test name timeout)
  scara_add_test(${name} SOURCES ${name}.cpp LIBS nlohmann_json::nlohmann_json ${ARGN} LABELS fault TIMEOUT ${timeout}
                 SERIAL DEPENDS scara_plant scara_controller scara_trajgen scara_monitor scara_inproc
                 scara_rogue_commander scara_cpu_hog)
endfunction()

# SIGKILL / SIGSTOP of every process (domains 150..161) and the rogue flood (162).
scara_fault_test(fault_campaign_test 180)
# topics.yaml and the scenario fuzzed key by key (domain 170 for the plant's accepted variants).
scara_fault_test(fault_config_fuzz_test 600 yaml-cpp)
# Output folder read-only / full (domains 165..169), in a private mount namespace (root).
scara_fault_test(fault_output_test 180)
# Realtime command loss: the only controller SIGSTOPped (domain 178).
scara_fault_test(command_loss_realtime_test 180 scara::monitor_report)

# Under load (issue 13): stalls the monitor must survive, orphans, /dev/shm leftovers (domains 210..219).
scara_fault_test(load_test 300)

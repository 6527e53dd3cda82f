# The deployment across hosts in network namespaces (docs/multi-host.md), label multihost. Root
# only: CI runs the suite as root. One ctest per test case, each with its own DDS domain (100..107)
# and namespaces; the realtime ones run alone (RUN_SERIAL: a realtime loop beside another test's
# measures the other test). MultiHost.Cleanup removes what a killed test may have left.
set(SCARA_MULTIHOST_PYTHON /usr/bin/python3)
set(multihost_test ${CMAKE_CURRENT_SOURCE_DIR}/multihost_test.py)
foreach(pair "LockstepAcrossThreeNamespacesEqualsInproc:test_lockstep_across_three_namespaces_equals_inproc:0"
             "RealtimeTenSecondsAcrossNamespaces:test_realtime_ten_seconds_across_namespaces_reports_misses_and_latency:1"
             "ActiveControllersLinkDownFailsOverToAStandbyOnAnotherHost:test_active_controllers_link_down_fails_over_to_the_standby_on_another_host:1"
             "LinkDownWithoutAStandbyStopsByTheCommandLossPolicy:test_without_a_standby_the_link_down_stops_the_arm_by_the_command_loss_policy:1"
             "MonitorPartitionLosesSamplesTheLoopCarriesOn:test_the_monitors_partition_loses_samples_the_loop_carries_on:1"
             "CycloneControllerInItsOwnNamespaceDrivesThePlant:test_the_cyclone_controller_in_its_own_namespace_drives_the_plant:0"
             "SecureAcrossNamespaces:test_secure_across_namespaces:0"
             "PacketsGoOnlyBetweenTheNamespaces:test_packets_go_only_between_the_namespaces_addresses:0")
  string(REPLACE ":" ";" parts ${pair})
  list(GET parts 0 name)
  list(GET parts 1 method)
  list(GET parts 2 serial)
  add_test(NAME MultiHost.${name} COMMAND ${SCARA_MULTIHOST_PYTHON} ${multihost_test} -v MultiHost.${method})
  set_tests_properties(MultiHost.${name} PROPERTIES LABELS multihost TIMEOUT 300 RUN_SERIAL ${serial}
                       ENVIRONMENT "SCARA_BUILD_DIR=${PROJECT_BINARY_DIR}" FIXTURES_REQUIRED scara_multihost)
endforeach()
add_test(NAME MultiHost.Cleanup COMMAND ${SCARA_MULTIHOST_PYTHON} ${multihost_test} --cleanup)
set_tests_properties(MultiHost.Cleanup PROPERTIES LABELS multihost TIMEOUT 60 FIXTURES_CLEANUP scara_multihost)

# Fast DDS <-> Cyclone DDS interoperability (label interop, docs/interop.md). Needs both the Fast
# DDS nodes and the Cyclone executables; skipped where Cyclone DDS is not found. Each test uses
# its own DDS domain id in 201..210 (the Fast DDS tests use 21..81).
if(NOT TARGET scara_plant OR NOT TARGET scara_cyclone_controller)
  message(STATUS "interop tests not built (needs the Fast DDS nodes and Cyclone DDS)")
  return()
endif()

scara_add_test(interop_config_test SOURCES interop_config_test.cpp
               LIBS scara_cyclone_support nlohmann_json::nlohmann_json LABELS interop TIMEOUT 120)
# The end-to-end tests: as scara_add_test, plus RUN_SERIAL (as tests/dds does for its loop tests):
# each runs six or seven processes and, for the swap, a realtime loop; CI runs ctest -j2 on 2
# cores, and a neighbouring test would turn the realtime run's misses into a measure of it.
add_executable(interop_loop_test interop_loop_test.cpp)
target_link_libraries(interop_loop_test PRIVATE nlohmann_json::nlohmann_json GTest::gtest GTest::gtest_main)
target_compile_definitions(interop_loop_test PRIVATE SCARA_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                                     SCARA_BINARY_DIR="${PROJECT_BINARY_DIR}")
scara_set_warnings(interop_loop_test)
gtest_discover_tests(interop_loop_test WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
                     PROPERTIES TIMEOUT 400 LABELS interop RUN_SERIAL TRUE DISCOVERY_TIMEOUT 30)
if(SCARA_HAVE_ARBITRATION)  # issue 4's hot-swap topics in the IDL (components/controller/cyclone)
  target_compile_definitions(interop_loop_test PRIVATE SCARA_HAVE_ARBITRATION=1)
endif()
# The end-to-end tests run the binaries; build them first.
add_dependencies(interop_config_test scara_cyclone_controller scara_cyclone_observer)
add_dependencies(interop_loop_test scara_plant scara_controller scara_trajgen scara_monitor scara_inproc
                 scara_cyclone_controller scara_cyclone_observer)

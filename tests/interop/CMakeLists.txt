# Fast DDS <-> Cyclone DDS interoperability (label interop, docs/interop.md). Needs both the Fast
# DDS nodes and the Cyclone executables; skipped where Cyclone DDS is not found. Each test uses
# its own DDS domain id in 201..210 (the Fast DDS tests use 21..81).
if(NOT TARGET scara_plant OR NOT TARGET scara_cyclone_controller)
  message(STATUS "interop tests not built (needs the Fast DDS nodes and Cyclone DDS)")
  return()
endif()

scara_add_test(interop_config_test SOURCES interop_config_test.cpp
               LIBS scara_cyclone_support nlohmann_json::nlohmann_json LABELS interop TIMEOUT 120)
# The end-to-end tests: six or seven processes each and, for the swap, a realtime loop (SERIAL).
scara_add_test(interop_loop_test SOURCES interop_loop_test.cpp LIBS nlohmann_json::nlohmann_json LABELS interop
               TIMEOUT 400 SERIAL DEPENDS scara_plant scara_controller scara_trajgen scara_monitor scara_inproc
               scara_cyclone_controller scara_cyclone_observer)
if(SCARA_HAVE_ARBITRATION)  # issue 4's hot-swap topics in the IDL (components/nodes/cyclone_controller)
  target_compile_definitions(interop_loop_test PRIVATE SCARA_HAVE_ARBITRATION=1)
endif()
add_dependencies(interop_config_test scara_cyclone_controller scara_cyclone_observer)
# --fault and --swap-at with the Cyclone controller, lockstep against in-process (domains 216..218).
scara_add_test(interop_faults_test SOURCES interop_faults_test.cpp LIBS nlohmann_json::nlohmann_json LABELS interop
               TIMEOUT 600 DEPENDS scara_plant scara_trajgen scara_monitor scara_inproc scara_cyclone_controller)

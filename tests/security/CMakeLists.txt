# DDS Security of the command path (label security; docs/security.md). Each test uses its own DDS
# domain id (180..187) and generates its own keys and certificates into build/test-runs/.
if(NOT TARGET scara_plant OR NOT TARGET scara_rogue_commander)
  return()
endif()

find_program(SCARA_OPENSSL openssl)
if(NOT SCARA_OPENSSL)
  message(WARNING "openssl not found: the security tests are not built")
  return()
endif()

# SERIAL as tests/dds: four processes and a real-time loop each on 2 shared cores.
scara_add_test(security_test SOURCES security_test.cpp LIBS nlohmann_json::nlohmann_json LABELS security TIMEOUT 180
               SERIAL DEPENDS scara_plant scara_controller scara_trajgen scara_monitor scara_inproc scara_rogue_commander)
target_include_directories(security_test PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../dds)

# DDS Security of the command path (label security; docs/security.md). Each test uses its own DDS
# domain id (180..199) and generates its own keys and certificates into build/test-runs/.
if(NOT TARGET scara_plant OR NOT TARGET scara_rogue_commander)
  return()
endif()

find_program(SCARA_OPENSSL openssl)
if(NOT SCARA_OPENSSL)
  message(WARNING "openssl not found: the security tests are not built")
  return()
endif()

add_executable(security_test security_test.cpp)
target_link_libraries(security_test PRIVATE nlohmann_json::nlohmann_json GTest::gtest GTest::gtest_main)
target_include_directories(security_test PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../dds)
target_compile_definitions(security_test PRIVATE SCARA_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                                  SCARA_BINARY_DIR="${PROJECT_BINARY_DIR}")
scara_set_warnings(security_test)
# RUN_SERIAL as tests/dds: four processes and a real-time loop each on 2 shared cores.
gtest_discover_tests(security_test WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
                     PROPERTIES TIMEOUT 180 LABELS security RUN_SERIAL TRUE DISCOVERY_TIMEOUT 30)
add_dependencies(security_test scara_plant scara_controller scara_trajgen scara_monitor scara_inproc
                 scara_rogue_commander)

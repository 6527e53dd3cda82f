# The distributed loop's tests (label dds). Each test uses its own DDS domain id (21..81).
if(NOT TARGET scara_plant)
  return()
endif()

add_executable(scara_rogue_commander rogue_commander.cpp)
target_link_libraries(scara_rogue_commander PRIVATE scara::dds_common scara::msgs_fastdds CLI11::CLI11 spdlog::spdlog)
scara_set_warnings(scara_rogue_commander)

scara_add_test(dds_loop_test SOURCES dds_loop_test.cpp LIBS nlohmann_json::nlohmann_json LABELS dds TIMEOUT 180)
# The end-to-end tests run the binaries; build them first.
add_dependencies(dds_loop_test scara_plant scara_controller scara_trajgen scara_monitor scara_inproc
                 scara_rogue_commander)

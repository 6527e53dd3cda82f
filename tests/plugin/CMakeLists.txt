# Control-law plugins (docs/control-laws.md; label plugin). The plugins the tests load:
#   pd_gravity                examples/pd_gravity_law built in the tree (Install.PluginExample builds
#                             the same source against the installed package)
#   misbehaving               a law that throws in configure, answers NaN or an absurd torque, or
#                             blocks, each from a time its parameters set
#   no_entry_point_law        a MODULE without the entry point
#   wrong_version_law         a plugin that reports another interface version
scara_add_control_law(pd_gravity SOURCES ${PROJECT_SOURCE_DIR}/examples/pd_gravity_law/pd_gravity_law.cpp
                      LINK_LIBRARIES scara::model)
scara_add_control_law(misbehaving SOURCES misbehaving_law.cpp LINK_LIBRARIES scara::model)
add_library(no_entry_point_law MODULE no_entry_point_law.cpp)
scara_add_control_law(wrong_version_law SOURCES wrong_version_law.cpp)

set(SCARA_PLUGINS pd_gravity misbehaving no_entry_point_law wrong_version_law)
set(SCARA_PLUGIN_TEST_DEPENDS scara_inproc ${SCARA_PLUGINS})
if(TARGET scara_plant)
  list(APPEND SCARA_PLUGIN_TEST_DEPENDS scara_plant scara_controller scara_trajgen scara_monitor)
endif()
if(TARGET scara_cyclone_controller)
  list(APPEND SCARA_PLUGIN_TEST_DEPENDS scara_cyclone_controller)
endif()
# Domains 163, 164, 168, 188 and 190..196; SERIAL: the realtime cases (and the lockstep ones) run loops.
scara_add_test(law_plugin_test SOURCES law_plugin_test.cpp LIBS nlohmann_json::nlohmann_json scara::scenario LABELS plugin
               TIMEOUT 300 SERIAL DEPENDS ${SCARA_PLUGIN_TEST_DEPENDS})
target_include_directories(law_plugin_test PRIVATE ${PROJECT_SOURCE_DIR}/tests/dds)
target_compile_definitions(law_plugin_test PRIVATE SCARA_PLUGIN_DIR="${CMAKE_CURRENT_BINARY_DIR}"
                                                   SCARA_WITH_DDS=$<BOOL:$<TARGET_EXISTS:scara_plant>>
                                                   SCARA_WITH_CYCLONE=$<BOOL:$<TARGET_EXISTS:scara_cyclone_controller>>)

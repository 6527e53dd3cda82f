# The Cyclone DDS part (issue 6, docs/interop.md): the wire types for Cyclone and the participant
# with the QoS translation, which scara_cyclone_controller (components/nodes/cyclone_controller) and
# scara_cyclone_observer (components/nodes/cyclone_observer) are built on. Optional: built only where the
# CycloneDDS CMake package (Debian: cyclonedds-dev, cyclonedds-tools) and tinyxml2 are found, so
# that a checkout without Cyclone still builds. Links Cyclone; never Fast DDS.
find_package(CycloneDDS QUIET)
find_package(tinyxml2 QUIET)
if(NOT CycloneDDS_FOUND OR NOT tinyxml2_FOUND)
  message(STATUS "Cyclone DDS interop executables not built (CycloneDDS found: ${CycloneDDS_FOUND}, "
                 "tinyxml2 found: ${tinyxml2_FOUND})")
  return()
endif()

# Wire types: Cyclone's C types generated at build time by idlc from the one idl/scara_msgs.idl
# into this build folder (never committed). Same type names as Fast DDS's (scara::msg::JointState...).
idlc_generate(TARGET scara_msgs_cyclone_generated FILES ${PROJECT_SOURCE_DIR}/idl/scara_msgs.idl)
add_library(scara_msgs_cyclone STATIC)
target_link_libraries(scara_msgs_cyclone PRIVATE scara_msgs_cyclone_generated PUBLIC CycloneDDS::ddsc)
target_include_directories(scara_msgs_cyclone SYSTEM PUBLIC ${CMAKE_CURRENT_BINARY_DIR})
set_target_properties(scara_msgs_cyclone PROPERTIES LINKER_LANGUAGE C)

# The Cyclone participant and QoS translation, on the vendor-neutral node runtime
# (components/nodes/node_runtime: topics config, skeleton, clock, signals) that the Fast DDS nodes share.
add_library(scara_cyclone_support cyclone_dds.cpp)
target_include_directories(scara_cyclone_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(scara_cyclone_support PUBLIC scara_msgs_cyclone scara::node_runtime scara::scenario scara::loop_core
                                             CLI11::CLI11 spdlog::spdlog PRIVATE yaml-cpp tinyxml2::tinyxml2)
# Issue 4's hot swap by plant arbitration (PromotionRequest/ArbitrationStatus topics) is on its way
# to the dds branch; the Cyclone side takes part where the IDL has it (SCARA_HAVE_ARBITRATION).
file(READ ${PROJECT_SOURCE_DIR}/idl/scara_msgs.idl SCARA_IDL_TEXT)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/idl/scara_msgs.idl)
string(FIND "${SCARA_IDL_TEXT}" "struct PromotionRequest" SCARA_PROMOTION_AT)
string(FIND "${SCARA_IDL_TEXT}" "struct ArbitrationStatus" SCARA_ARBITRATION_AT)
if(NOT SCARA_PROMOTION_AT EQUAL -1 AND NOT SCARA_ARBITRATION_AT EQUAL -1)
  target_compile_definitions(scara_cyclone_support PUBLIC SCARA_HAVE_ARBITRATION=1)
  set(SCARA_HAVE_ARBITRATION ON CACHE INTERNAL "IDL has the hot-swap topics")
else()
  set(SCARA_HAVE_ARBITRATION OFF CACHE INTERNAL "IDL has the hot-swap topics")
endif()
scara_set_warnings(scara_cyclone_support)


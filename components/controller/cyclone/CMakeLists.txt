# The Cyclone DDS side of the loop (issue 6, docs/interop.md): scara_cyclone_controller (the same
# control core on Cyclone's C API) and scara_cyclone_observer (checks every topic). Optional: built
# only where the CycloneDDS CMake package (Debian: cyclonedds-dev, cyclonedds-tools) and tinyxml2
# are found, so that a checkout without Cyclone still builds. Links Cyclone; never Fast DDS.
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

# Vendor-neutral pieces of components/dds_common (topics config, monotonic clock, stop signals) are
# compiled in from their sources: the scara::dds_common library itself links Fast DDS.
set(SCARA_DDS_COMMON_DIR ${PROJECT_SOURCE_DIR}/components/dds_common)
add_library(scara_cyclone_support cyclone_dds.cpp ${SCARA_DDS_COMMON_DIR}/src/config.cpp
                                  ${SCARA_DDS_COMMON_DIR}/src/clock.cpp ${SCARA_DDS_COMMON_DIR}/src/signals.cpp
                                  ${SCARA_DDS_COMMON_DIR}/src/realtime.cpp ${SCARA_DDS_COMMON_DIR}/src/node_main.cpp)
target_include_directories(scara_cyclone_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR} ${SCARA_DDS_COMMON_DIR}/include)
target_link_libraries(scara_cyclone_support PUBLIC scara_msgs_cyclone scara::scenario scara::loop_core CLI11::CLI11
                                             spdlog::spdlog PRIVATE yaml-cpp tinyxml2::tinyxml2)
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

add_library(scara_cyclone_controller_node cyclone_controller.cpp conversions.cpp)
target_link_libraries(scara_cyclone_controller_node PUBLIC scara_cyclone_support scara::controller_core
                                                           scara::scenario nlohmann_json::nlohmann_json)
scara_set_warnings(scara_cyclone_controller_node)

add_executable(scara_cyclone_controller controller_main.cpp)
target_link_libraries(scara_cyclone_controller PRIVATE scara_cyclone_controller_node CLI11::CLI11 spdlog::spdlog)
scara_set_warnings(scara_cyclone_controller)

add_library(scara_cyclone_observer_node observer.cpp)
target_link_libraries(scara_cyclone_observer_node PUBLIC scara_cyclone_support nlohmann_json::nlohmann_json)
scara_set_warnings(scara_cyclone_observer_node)

add_executable(scara_cyclone_observer observer_main.cpp)
target_link_libraries(scara_cyclone_observer PRIVATE scara_cyclone_observer_node scara::scenario CLI11::CLI11
                                                     spdlog::spdlog)
scara_set_warnings(scara_cyclone_observer)

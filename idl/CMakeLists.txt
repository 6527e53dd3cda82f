# Wire types: generated at build time from scara_msgs.idl by fastddsgen into the build tree
# (never committed) and compiled into scara::msgs_fastdds. Only node libraries link it.
find_package(fastcdr REQUIRED)
find_package(fastrtps REQUIRED)
find_program(FASTDDSGEN_EXECUTABLE fastddsgen REQUIRED)

set(SCARA_IDL ${CMAKE_CURRENT_SOURCE_DIR}/scara_msgs.idl)
set(SCARA_IDL_OUT ${CMAKE_CURRENT_BINARY_DIR}/generated)
set(SCARA_IDL_GENERATED
    ${SCARA_IDL_OUT}/scara_msgs.h ${SCARA_IDL_OUT}/scara_msgs.cxx
    ${SCARA_IDL_OUT}/scara_msgsPubSubTypes.h ${SCARA_IDL_OUT}/scara_msgsPubSubTypes.cxx)

add_custom_command(
  OUTPUT ${SCARA_IDL_GENERATED}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${SCARA_IDL_OUT}
  COMMAND ${FASTDDSGEN_EXECUTABLE} -replace -d ${SCARA_IDL_OUT} ${SCARA_IDL}
  DEPENDS ${SCARA_IDL}
  COMMENT "fastddsgen scara_msgs.idl"
  VERBATIM)

add_library(scara_msgs_fastdds ${SCARA_IDL_OUT}/scara_msgs.cxx ${SCARA_IDL_OUT}/scara_msgsPubSubTypes.cxx)
add_library(scara::msgs_fastdds ALIAS scara_msgs_fastdds)
# The generated code is not ours: its include dir is SYSTEM so its warnings stay out of our builds.
target_include_directories(scara_msgs_fastdds SYSTEM PUBLIC ${SCARA_IDL_OUT})
target_link_libraries(scara_msgs_fastdds PUBLIC fastrtps fastcdr)
set_target_properties(scara_msgs_fastdds PROPERTIES POSITION_INDEPENDENT_CODE ON)

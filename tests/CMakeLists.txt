find_package(GTest REQUIRED)
include(GoogleTest)

# scara_add_test(NAME SOURCES src... LIBS lib... [LABELS l...] [TIMEOUT s] [SERIAL] [DEPENDS target...])
# One GoogleTest executable per test file, registered with ctest test by test. SERIAL: the test
# runs processes and a realtime loop (RUN_SERIAL: CI runs ctest -j2 on 2 cores, and a neighbouring
# test would turn the loop's misses into a measure of it). DEPENDS: the binaries it runs.
function(scara_add_test name)
  cmake_parse_arguments(ARG "SERIAL" "TIMEOUT" "SOURCES;LIBS;LABELS;DEPENDS" ${ARGN})
  # tests/support/shm_segments.cpp: every test binary removes at its end the data-sharing segments
  # its processes left in /dev/shm (issue 27).
  add_executable(${name} ${ARG_SOURCES} ${PROJECT_SOURCE_DIR}/tests/support/shm_segments.cpp)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/tests/support)
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} GTest::gtest GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE SCARA_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                             SCARA_BINARY_DIR="${PROJECT_BINARY_DIR}")
  scara_set_warnings(${name})
  if(NOT ARG_TIMEOUT)
    set(ARG_TIMEOUT 120)
  endif()
  set(serial "")
  if(ARG_SERIAL)
    set(serial RUN_SERIAL TRUE)
  endif()
  gtest_discover_tests(${name} WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
                       PROPERTIES TIMEOUT ${ARG_TIMEOUT} LABELS "${ARG_LABELS}" ${serial} DISCOVERY_TIMEOUT 30)
  if(ARG_DEPENDS)
    add_dependencies(${name} ${ARG_DEPENDS})
  endif()
endfunction()

# Test folders, one per area; each is optional so that a checkout without the DDS layer builds.
foreach(area core loop model dds interop security fault install launcher report sweep multihost layout plugin dashboard)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${area}/CMakeLists.txt)
    add_subdirectory(${area})
  endif()
endforeach()

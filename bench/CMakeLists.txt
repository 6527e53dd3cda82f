# Benchmarks: never run by ctest. bench/run runs them and writes docs/benchmarks.md.
find_package(benchmark 1.7 QUIET)
if(NOT benchmark_FOUND)
  message(STATUS "Google Benchmark not found: bench/ targets skipped")
  return()
endif()

# The cores a benchmark touches, and where the scenario files are.
add_library(scara_bench_fixtures INTERFACE)
target_include_directories(scara_bench_fixtures INTERFACE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(scara_bench_fixtures INTERFACE scara::inproc_loop scara::scenario)
target_compile_definitions(scara_bench_fixtures INTERFACE SCARA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# Google Benchmark timings of controller, fuzzy basis, plant and in-process loop.
add_executable(scara_controller_bench controller_bench.cpp ${PROJECT_SOURCE_DIR}/tests/support/allocation_counter.cpp)
target_link_libraries(scara_controller_bench PRIVATE scara_bench_fixtures benchmark::benchmark)
scara_set_warnings(scara_controller_bench)

# Fixed-work driver for valgrind --tool=callgrind (instructions per update, load-independent).
add_executable(scara_bench_instructions instruction_driver.cpp)
target_link_libraries(scara_bench_instructions PRIVATE scara_bench_fixtures)
scara_set_warnings(scara_bench_instructions)

# Fast DDS ping-pong of the loop's messages and QoS: the middleware floor of the loop latency.
if(TARGET scara::dds_common AND TARGET scara::msgs_fastdds)
  add_executable(scara_bench_pingpong dds_pingpong.cpp)
  target_link_libraries(scara_bench_pingpong PRIVATE scara::dds_common scara::msgs_fastdds CLI11::CLI11)
  scara_set_warnings(scara_bench_pingpong)
endif()

# The same ping-pong on Cyclone DDS (the other vendor's floor), built where the Cyclone side is.
if(TARGET scara_cyclone_support)
  add_executable(scara_bench_cyclone_pingpong cyclone_pingpong.cpp)
  target_include_directories(scara_bench_cyclone_pingpong PRIVATE ${PROJECT_SOURCE_DIR}/components/nodes/cyclone_runtime)
  target_link_libraries(scara_bench_cyclone_pingpong PRIVATE scara_cyclone_support CLI11::CLI11)
  scara_set_warnings(scara_bench_cyclone_pingpong)
endif()

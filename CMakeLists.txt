cmake_minimum_required(VERSION 3.22)
project(scara_fadsc VERSION 0.1.0 LANGUAGES C CXX)

# Distributed SCARA trajectory tracking: pure Eigen cores per component, thin DDS nodes around
# them, and the in-process loop that joins the cores without DDS. See README.md and docs/.

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
# The cores' static libraries are linked into control-law plugins (MODULE libraries) too, in the
# tree and from the installed package (docs/control-laws.md): they must be position independent.
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(SCARA_BUILD_TESTS "Build the GoogleTest suite" ON)
option(SCARA_BUILD_DDS "Build the Fast DDS nodes and executables" ON)
option(SCARA_BUILD_BENCH "Build the benchmarks in bench/ (needs Google Benchmark)" ON)
option(SCARA_BUILD_CYCLONE "Build the Cyclone DDS interop executables where Cyclone DDS is found" ON)

include(cmake/warnings.cmake)
include(cmake/scara_control_law.cmake)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(spdlog REQUIRED)

# Pure cores: Eigen only (the scenario loader adds yaml-cpp, the report writer nlohmann_json).
add_subdirectory(components/common)
add_subdirectory(components/model)
add_subdirectory(components/trajgen)
add_subdirectory(components/plant)
add_subdirectory(components/controller)
add_subdirectory(components/loop)
add_subdirectory(components/monitor)
add_subdirectory(components/scenario)
add_subdirectory(components/inproc)
# The nodes (components/nodes, docs/architecture.md): apart from the cores above, which never
# include them. First the vendor-neutral node runtime, which the Fast DDS and the Cyclone nodes share.
add_subdirectory(components/nodes/node_runtime)

if(SCARA_BUILD_DDS AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/idl/CMakeLists.txt)
  # Wire types, the Fast DDS runtime, then one thin node per component (docs/dds.md).
  add_subdirectory(idl)
  add_subdirectory(components/nodes/fastdds_runtime)
  foreach(node plant controller trajgen monitor dashboard_feed)
    add_subdirectory(components/nodes/${node})
  endforeach()
endif()

# Cyclone DDS side (docs/interop.md): built only where the CycloneDDS package is found.
if(SCARA_BUILD_CYCLONE AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/components/nodes/cyclone_runtime/CMakeLists.txt)
  add_subdirectory(components/nodes/cyclone_runtime)
  if(TARGET scara_cyclone_support)  # Cyclone DDS and tinyxml2 were found
    add_subdirectory(components/nodes/cyclone_controller)
    add_subdirectory(components/nodes/cyclone_observer)
  endif()
endif()

if(SCARA_BUILD_BENCH AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/bench/CMakeLists.txt)
  add_subdirectory(bench)  # after the DDS sides: it measures them
endif()

# Install rules and the scara_fadsc CMake package (docs/building.md "Installing").
include(cmake/install.cmake)

if(SCARA_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()

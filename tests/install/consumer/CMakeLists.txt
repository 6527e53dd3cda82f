# A project outside the repository that uses the installed cores (tests/install/CMakeLists.txt
# configures it against a freshly installed prefix). It knows nothing of the source tree: the
# package, the headers and the libraries all come from find_package(scara_fadsc).
cmake_minimum_required(VERSION 3.22)
project(scara_consumer LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(scara_fadsc 0.1 CONFIG REQUIRED)
message(STATUS "scara_fadsc ${scara_fadsc_VERSION} from ${scara_fadsc_DIR}")

add_executable(scara_consumer main.cpp)
target_link_libraries(scara_consumer PRIVATE scara::model scara::controller_core scara::inproc_loop
                                             scara::scenario scara::monitor_report)
# The package's scenario folder (<prefix>/share/scara_fadsc/deploy/scenarios), set by its config file.
target_compile_definitions(scara_consumer PRIVATE SCARA_SCENARIO_DIR="${scara_fadsc_SCENARIO_DIR}")

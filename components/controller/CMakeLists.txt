add_library(scara_controller_core src/control_laws.cpp src/ctc_controller.cpp src/dsc_controller.cpp src/fadsc_controller.cpp src/fuzzy_basis.cpp src/plugin_controller.cpp)
add_library(scara::controller_core ALIAS scara_controller_core)
target_include_directories(scara_controller_core PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(scara_controller_core PUBLIC scara::model PRIVATE ${CMAKE_DL_LIBS})
scara_set_warnings(scara_controller_core)

# The controller side of the loop for every transport (scara/controller/controller_runner.hpp):
# pairing, faults, join period, tracking mode, compute time, status cadence. The Fast DDS and the
# Cyclone DDS controller nodes are its two transports.
add_library(scara_controller_runner src/controller_runner.cpp)
add_library(scara::controller_runner ALIAS scara_controller_runner)
target_link_libraries(scara_controller_runner PUBLIC scara::controller_core scara::loop_core)
scara_set_warnings(scara_controller_runner)

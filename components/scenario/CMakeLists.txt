add_library(scara_scenario src/scenario.cpp src/factory.cpp)
add_library(scara::scenario ALIAS scara_scenario)
target_include_directories(scara_scenario PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(scara_scenario PUBLIC scara::plant_core scara::controller_core scara::trajgen_core scara::loop_core
                                      PRIVATE yaml-cpp)
scara_set_warnings(scara_scenario)

# scara_cyclone_controller: the controller runner (scara/controller/controller_runner.hpp) on
# Cyclone DDS's C API (components/nodes/cyclone_runtime), the Cyclone twin of components/nodes/controller.
add_library(scara_cyclone_controller_node cyclone_controller.cpp conversions.cpp)
target_link_libraries(scara_cyclone_controller_node PUBLIC scara_cyclone_support scara::controller_runner
                                                           scara::scenario nlohmann_json::nlohmann_json)
scara_set_warnings(scara_cyclone_controller_node)

add_executable(scara_cyclone_controller controller_main.cpp)
target_link_libraries(scara_cyclone_controller PRIVATE scara_cyclone_controller_node CLI11::CLI11 spdlog::spdlog)
scara_set_warnings(scara_cyclone_controller)


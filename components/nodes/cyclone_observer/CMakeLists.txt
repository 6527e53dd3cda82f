# scara_cyclone_observer: a Cyclone DDS participant that checks every topic of a run (docs/interop.md
# "The observer"). Not a controller: it only reads.
add_library(scara_cyclone_observer_node observer.cpp)
target_link_libraries(scara_cyclone_observer_node PUBLIC scara_cyclone_support nlohmann_json::nlohmann_json)
scara_set_warnings(scara_cyclone_observer_node)

add_executable(scara_cyclone_observer observer_main.cpp)
target_link_libraries(scara_cyclone_observer PRIVATE scara_cyclone_observer_node scara::scenario CLI11::CLI11
                                                     spdlog::spdlog)
scara_set_warnings(scara_cyclone_observer)

add_library(scara_inproc_loop src/closed_loop.cpp)
add_library(scara::inproc_loop ALIAS scara_inproc_loop)
target_include_directories(scara_inproc_loop PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(scara_inproc_loop PUBLIC scara::plant_core scara::controller_core scara::trajgen_core scara::period_core
                                        scara::monitor_core scara::scenario)
scara_set_warnings(scara_inproc_loop)

add_executable(scara_inproc src/inproc_main.cpp)
target_link_libraries(scara_inproc PRIVATE scara::inproc_loop scara::scenario scara::monitor_report scara::provenance
                                          CLI11::CLI11 spdlog::spdlog)
scara_set_warnings(scara_inproc)

add_executable(scara_paper_tables src/paper_tables_main.cpp)
target_link_libraries(scara_paper_tables PRIVATE scara::inproc_loop scara::scenario CLI11::CLI11 spdlog::spdlog)
scara_set_warnings(scara_paper_tables)

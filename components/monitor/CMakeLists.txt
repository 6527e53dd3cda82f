# Metrics core: header-only, Eigen only.
add_library(scara_monitor_core INTERFACE)
add_library(scara::monitor_core ALIAS scara_monitor_core)
target_include_directories(scara_monitor_core INTERFACE $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(scara_monitor_core INTERFACE scara::common)

# report.json / trace.csv writers (adds nlohmann_json).
add_library(scara_monitor_report src/report.cpp)
add_library(scara::monitor_report ALIAS scara_monitor_report)
target_link_libraries(scara_monitor_report PUBLIC scara::monitor_core scara::loop_core nlohmann_json::nlohmann_json)
scara_set_warnings(scara_monitor_report)

# Where a report came from (report.json "provenance"): node side, for the mains.
add_subdirectory(provenance)

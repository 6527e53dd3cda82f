# scara_dashboard_feed: thin DDS node around scara::LiveView (the live view's decimation core);
# deploy/dashboard runs it and streams its frames to the page (docs/dashboard.md).
add_library(scara_dashboard_feed_node feed_node.cpp conversions.cpp)
target_include_directories(scara_dashboard_feed_node PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(scara_dashboard_feed_node PUBLIC scara::monitor_core scara::loop_core scara::scenario
                                                       scara::dds_common scara::msgs_fastdds
                                                       nlohmann_json::nlohmann_json)
scara_set_warnings(scara_dashboard_feed_node)

add_executable(scara_dashboard_feed main.cpp)
target_link_libraries(scara_dashboard_feed PRIVATE scara_dashboard_feed_node CLI11::CLI11 spdlog::spdlog)
scara_set_warnings(scara_dashboard_feed)

# The loop's decisions as pure cores (Eigen/std only): release schedule, arbiter, command-loss
# policy, fault schedule. The plant node, the controller node and the in-process loop all call
# them, so every mode makes the same decisions (docs/loop-decisions.md).
add_library(scara_loop_core src/arbiter.cpp src/command_loss.cpp src/fault_schedule.cpp src/decision_record.cpp src/lockstep_wait.cpp src/swap_schedule.cpp
                            src/release_schedule.cpp)
add_library(scara::loop_core ALIAS scara_loop_core)
target_include_directories(scara_loop_core PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(scara_loop_core PUBLIC scara::common)
scara_set_warnings(scara_loop_core)

# The period written once (loop/period_core.hpp): the cores above over the plant core. The
# in-process loop and the plant node are its two drivers.
add_library(scara_period_core src/period_core.cpp)
add_library(scara::period_core ALIAS scara_period_core)
target_link_libraries(scara_period_core PUBLIC scara::loop_core scara::plant_core)
scara_set_warnings(scara_period_core)

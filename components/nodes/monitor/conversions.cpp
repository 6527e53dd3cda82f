#include "conversions.hpp"

#include <cmath>

#include "scara/dds/joint_arrays.hpp"


namespace scara::monitor_node {

JointVector position_of(const msg::JointState& state) noexcept { return dds::joints_of(state.position()); }
JointVector position_of(const msg::JointReference& reference) noexcept { return dds::joints_of(reference.position()); }
JointVector torque_of(const msg::TorqueCommand& command) noexcept { return dds::joints_of(command.torque()); }

std::int64_t compute_time_of(const msg::TorqueCommand& command) noexcept {
  // The IDL's -1 (or any negative value) means "not measured"; both controllers measure.
  return command.compute_time_ns() >= 0 ? command.compute_time_ns() : -1;
}

}  // namespace scara::monitor_node

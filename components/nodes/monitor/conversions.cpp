#include "conversions.hpp"

#include <cmath>


namespace scara::monitor_node {

JointVector position_of(const msg::JointState& state) noexcept {
  JointVector out;
  for (int j = 0; j < kJointCount; ++j) out(j) = state.position()[j];
  return out;
}

JointVector position_of(const msg::JointReference& reference) noexcept {
  JointVector out;
  for (int j = 0; j < kJointCount; ++j) out(j) = reference.position()[j];
  return out;
}

JointVector torque_of(const msg::TorqueCommand& command) noexcept {
  JointVector out;
  for (int j = 0; j < kJointCount; ++j) out(j) = command.torque()[j];
  return out;
}

std::int64_t compute_time_of(const msg::TorqueCommand& command) noexcept {
  // The IDL's -1 (or any negative value) means "not measured"; both controllers measure.
  return command.compute_time_ns() >= 0 ? command.compute_time_ns() : -1;
}

}  // namespace scara::monitor_node

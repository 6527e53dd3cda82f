#pragma once
// The monitor node's one place for IDL <-> core conversions.

#include "scara/common/types.hpp"
#include "scara_msgs.h"

namespace scara::monitor_node {

JointVector position_of(const msg::JointState& state) noexcept;
JointVector position_of(const msg::JointReference& reference) noexcept;
JointVector torque_of(const msg::TorqueCommand& command) noexcept;
std::int64_t compute_time_of(const msg::TorqueCommand& command) noexcept;  // update() time, ns (< 0: none)

}  // namespace scara::monitor_node

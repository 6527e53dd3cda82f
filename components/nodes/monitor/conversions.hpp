#pragma once
// The monitor node's one place for IDL <-> core conversions.

#include "scara/common/types.hpp"
#include "scara_msgs.h"

namespace scara::monitor_node {

JointVector position_of(const msg::JointState& state) noexcept;
JointVector position_of(const msg::JointReference& reference) noexcept;

}  // namespace scara::monitor_node

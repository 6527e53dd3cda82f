#pragma once
// The Fast DDS controller node's one place for IDL <-> core conversions.

#include <cstdint>

#include "scara/common/types.hpp"
#include "scara/controller/controller_runner.hpp"
#include "scara_msgs.h"

namespace scara::controller_node {

/// State k as the runner takes it: q, q̇, the plant's time and stamp, and τ_{k−1} (tracking mode).
StateSample from_msg(const msg::JointState& in) noexcept;
JointReference from_msg(const msg::JointReference& in) noexcept;
/// The TorqueCommand of `answer`, this writer's `seq`-th.
void to_msg(const ControllerAnswer& answer, std::uint64_t seq, std::int32_t controller_id,
            msg::TorqueCommand& out) noexcept;

}  // namespace scara::controller_node

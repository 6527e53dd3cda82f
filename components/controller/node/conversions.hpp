#pragma once
// The controller node's one place for IDL <-> core conversions.

#include <cstdint>

#include "scara/common/types.hpp"
#include "scara_msgs.h"

namespace scara::controller_node {

JointState from_msg(const msg::JointState& in) noexcept;
// The torque the plant applied over the period before this state (tracking mode).
JointVector applied_torque_of(const msg::JointState& in) noexcept;
JointReference from_msg(const msg::JointReference& in) noexcept;
void to_msg(const JointVector& torque, const msg::JointState& answered, std::uint64_t seq, std::int32_t controller_id,
            double adaptive_weight_norm, std::int64_t send_time_ns, msg::TorqueCommand& out) noexcept;
// How long update() took for this command (CLOCK_MONOTONIC ns), for the monitor.
void set_compute_time(std::int64_t compute_time_ns, msg::TorqueCommand& out) noexcept;

}  // namespace scara::controller_node

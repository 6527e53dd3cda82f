#pragma once
// The plant node's one place for IDL <-> core conversions.

#include <cstdint>

#include "scara/common/types.hpp"
#include "scara/loop/arbiter.hpp"
#include "scara/loop/command_loss.hpp"
#include "scara_msgs.h"

namespace scara::plant_node {


void to_msg(const JointState& state, std::uint64_t period, double sim_time_s, std::int64_t send_time_ns,
            msg::JointState& out) noexcept;
// The monitor's timing stamp on JointState k (docs/report-schema.md).
void set_timing(std::int64_t previous_latency_ns, std::uint64_t misses_before, std::int64_t wake_late_ns,
                msg::JointState& out) noexcept;
// Tracking mode: the torque applied over the period before state k (arbiter and command loss).
void set_applied_torque(const JointVector& applied, msg::JointState& out) noexcept;
JointVector torque_of(const msg::TorqueCommand& command) noexcept;
// LoopDecision k: whose answer the plant applied and how (the torque as applied, before saturation).
void to_msg(std::int64_t period, double sim_time_s, std::int64_t send_time_ns, const loop::PeriodDecision& decision,
            const loop::CommandLossPolicy::Output& applied, std::int32_t active_id, msg::LoopDecision& out) noexcept;

}  // namespace scara::plant_node

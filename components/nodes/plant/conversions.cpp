#include "conversions.hpp"

#include <cmath>

#include "plant_node.hpp"

namespace scara::plant_node {

void to_msg(const JointState& state, std::uint64_t period, double sim_time_s, std::int64_t send_time_ns,
            msg::JointState& out) noexcept {
  out.seq(period);
  out.sim_time_s(sim_time_s);
  out.send_time_ns(send_time_ns);
  for (int j = 0; j < kJointCount; ++j) {
    out.position()[j] = state.position(j);
    out.velocity()[j] = state.velocity(j);
  }
}

void set_timing(std::int64_t previous_latency_ns, std::uint64_t misses_before, std::int64_t wake_late_ns,
                msg::JointState& out) noexcept {
  out.previous_latency_ns(previous_latency_ns);
  out.deadline_misses(misses_before);
  out.wake_late_ns(wake_late_ns);
}

void set_applied_torque(const JointVector& applied, msg::JointState& out) noexcept {
  for (int j = 0; j < kJointCount; ++j) out.applied_torque()[static_cast<std::size_t>(j)] = applied(j);
}

JointVector torque_of(const msg::TorqueCommand& command) noexcept {
  JointVector torque;
  for (int j = 0; j < kJointCount; ++j) torque(j) = command.torque()[j];
  return torque;
}

void to_msg(std::int64_t period, double sim_time_s, std::int64_t send_time_ns, const loop::PeriodDecision& decision,
            const loop::CommandLossPolicy::Output& applied, std::int32_t active_id, msg::LoopDecision& out) noexcept {
  const bool from_answer = applied.mode == loop::CommandMode::kApplied;
  out.seq(static_cast<std::uint64_t>(period));
  out.sim_time_s(sim_time_s);
  out.send_time_ns(send_time_ns);
  out.controller_id(from_answer ? decision.controller_id : -1);
  out.mode(static_cast<std::int32_t>(applied.mode));
  out.from_standby(from_answer && decision.from_standby);
  out.active_controller_id(active_id);
  out.adaptive_weight_norm(from_answer ? decision.adaptive_weight_norm : 0.0);
  for (int j = 0; j < kJointCount; ++j) out.torque()[j] = applied.torque(j);
}

}  // namespace scara::plant_node

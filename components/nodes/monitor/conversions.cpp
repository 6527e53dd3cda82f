#include "conversions.hpp"

#include <algorithm>

#include <cmath>

#include "monitor_node.hpp"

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

namespace {

loop::ArbitrationEvent from_msg(const msg::ArbitrationRecord& r) noexcept {
  loop::ArbitrationEvent e;
  e.kind = r.kind() == 1 ? loop::EventKind::kSwap : loop::EventKind::kFailover;
  e.period = r.period();
  e.from = r.from_id();
  e.to = r.to_id();
  e.torque_step = r.torque_step();
  e.last_from_period = r.last_from_period();
  e.first_served_period = r.first_served_period();
  e.missed_periods = r.missed_periods();
  e.takeover_ns = r.takeover_ns();
  e.blend_periods = r.blend_periods();
  e.before_samples = r.before_samples();
  e.switch_period = r.switch_period();
  e.level_before_samples = r.level_before_samples();
  e.after_switch_samples = r.after_switch_samples();
  e.level_settled_samples = r.level_settled_samples();
  for (int j = 0; j < kJointCount; ++j) {
    const auto i = static_cast<std::size_t>(j);
    e.step(j) = r.step()[i];
    e.max_change_after(j) = r.max_change_after()[i];
    e.p99_change_before(j) = r.p99_change_before()[i];
    e.level_p99_before(j) = r.level_p99_before()[i];
    e.level_max_before(j) = r.level_max_before()[i];
    e.max_change_after_switch(j) = r.max_change_after_switch()[i];
    e.level_p99_settled(j) = r.level_p99_settled()[i];
    e.level_max_settled(j) = r.level_max_settled()[i];
  }
  return e;
}

// The arbiter's and the command-loss policy's record (loop::DecisionRecord; the events allocate, as before).
loop::DecisionRecord decisions_of(const msg::Metrics& m) noexcept {
  loop::DecisionRecord d;
  d.misses = m.deadline_misses();
  d.max_consecutive_misses = m.max_consecutive_misses();
  d.last_miss_period = m.last_miss_period();
  d.rejected.unknown_controller = m.rejected_unknown_controller();
  d.rejected.non_finite = m.rejected_non_finite();
  d.rejected.out_of_range = m.rejected_out_of_range();
  d.rejected.stale = m.rejected_stale();
  d.rejected.late = m.rejected_late();
  d.served_by_standby = m.served_by_standby();
  d.promotion_requests = m.promotion_requests();
  d.slew_limited_periods = m.slew_limited_periods();
  d.final_active_id = m.final_active_id();
  d.command_loss.hold_periods = m.hold_periods();
  d.command_loss.ramp_periods = m.ramp_periods();
  d.held_periods = m.held_periods();
  d.ramped_periods = m.ramped_periods();
  d.stopped_periods = m.stopped_periods();
  d.waiting_periods = m.waiting_periods();
  d.stop_period = m.command_loss_stop_period();
  const std::size_t count = std::min<std::size_t>(m.event_count(), m.events().size());
  for (std::size_t i = 0; i < count; ++i) d.events.push_back(from_msg(m.events()[i]));
  return d;
}

}  // namespace

PlantFigures from_msg(const msg::Metrics& m) noexcept {
  PlantFigures f;
  f.clock_mode = m.clock_mode();
  f.periods = m.periods();
  f.answered_after_longest_gap = m.answered_after_longest_gap();
  f.release_slips = m.release_slips();
  f.slipped_periods = m.slipped_periods();
  f.misses_host = m.misses_host();
  f.misses_loop = m.misses_loop();
  f.diverged = m.diverged();
  f.diverged_at_s = m.diverged_at_s();
  f.safe_stop = m.safe_stop();
  f.plant_solver_fallbacks = m.plant_solver_fallbacks();
  f.torque_rate_limited_periods = m.torque_rate_limited_periods();
  f.latency_samples = m.latency_samples();
  f.latency_ns = {m.latency_p50_ns(), m.latency_p90_ns(), m.latency_p99_ns(), m.latency_p999_ns(), m.latency_max_ns()};
  f.decisions = decisions_of(m);
  f.lockstep_watchdog_expiries = m.lockstep_watchdog_expiries();
  return f;
}

}  // namespace scara::monitor_node

#include "conversions.hpp"

#include <algorithm>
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

namespace {

void to_msg(const loop::ArbitrationEvent& e, msg::ArbitrationRecord& r) noexcept {
  r.kind(static_cast<std::int32_t>(e.kind));
  r.period(e.period);
  r.from_id(e.from);
  r.to_id(e.to);
  r.torque_step(e.torque_step);
  r.last_from_period(e.last_from_period);
  r.first_served_period(e.first_served_period);
  r.missed_periods(e.missed_periods);
  r.takeover_ns(e.takeover_ns);
  r.blend_periods(e.blend_periods);
  r.before_samples(e.before_samples);
  r.switch_period(e.switch_period);
  r.level_before_samples(e.level_before_samples);
  r.after_switch_samples(e.after_switch_samples);
  r.level_settled_samples(e.level_settled_samples);
  for (int j = 0; j < kJointCount; ++j) {
    const auto i = static_cast<std::size_t>(j);
    r.step()[i] = e.step(j);
    r.max_change_after()[i] = e.max_change_after(j);
    r.p99_change_before()[i] = e.p99_change_before(j);
    r.level_p99_before()[i] = e.level_p99_before(j);
    r.level_max_before()[i] = e.level_max_before(j);
    r.max_change_after_switch()[i] = e.max_change_after_switch(j);
    r.level_p99_settled()[i] = e.level_p99_settled(j);
    r.level_max_settled()[i] = e.level_max_settled(j);
  }
}

// The arbiter's and the command-loss policy's record (loop::DecisionRecord).
void set_decisions(const loop::DecisionRecord& d, msg::Metrics& out) noexcept {
  out.deadline_misses(d.misses);
  out.max_consecutive_misses(d.max_consecutive_misses);
  out.last_miss_period(d.last_miss_period);
  out.rejected_non_finite(d.rejected.non_finite);
  out.rejected_stale(d.rejected.stale);
  out.rejected_unknown_controller(d.rejected.unknown_controller);
  out.rejected_late(d.rejected.late);
  out.rejected_out_of_range(d.rejected.out_of_range);
  out.served_by_standby(d.served_by_standby);
  out.promotion_requests(d.promotion_requests);
  out.final_active_id(d.final_active_id);
  out.hold_periods(d.command_loss.hold_periods);
  out.ramp_periods(d.command_loss.ramp_periods);
  out.held_periods(d.held_periods);
  out.ramped_periods(d.ramped_periods);
  out.stopped_periods(d.stopped_periods);
  out.waiting_periods(d.waiting_periods);
  out.command_loss_stop_period(d.stop_period);
  out.slew_limited_periods(d.slew_limited_periods);
  const std::size_t count = std::min(out.events().size(), d.events.size());
  out.event_count(static_cast<std::uint32_t>(count));
  out.events_dropped(static_cast<std::uint32_t>(d.events.size() - count));
  for (std::size_t i = 0; i < count; ++i) to_msg(d.events[i], out.events()[i]);
}

}  // namespace

void to_msg(const RunFigures& figures, std::int64_t send_time_ns, msg::Metrics& out) noexcept {
  out.seq(figures.periods);
  out.sim_time_s(figures.sim_time_s);
  out.send_time_ns(send_time_ns);
  out.final_report(figures.final_report);
  out.clock_mode(figures.clock == ClockMode::kLockstep ? 1 : 2);
  out.periods(figures.periods);
  set_decisions(figures.decisions, out);
  out.answered_after_longest_gap(figures.answered_after_longest_gap);
  out.release_slips(figures.release_slips);
  out.slipped_periods(figures.slipped_periods);
  out.misses_host(figures.miss_causes.host);
  out.misses_loop(figures.miss_causes.loop);
  out.diverged(figures.diverged);
  out.diverged_at_s(figures.diverged_at_s);
  out.safe_stop(figures.safe_stop);
  out.plant_solver_fallbacks(figures.plant_solver_fallbacks);
  out.latency_samples(figures.latency.samples);
  out.latency_p50_ns(figures.latency.p50_ns);
  out.latency_p90_ns(figures.latency.p90_ns);
  out.latency_p99_ns(figures.latency.p99_ns);
  out.latency_p999_ns(figures.latency.p999_ns);
  out.latency_max_ns(figures.latency.max_ns);
  out.lockstep_watchdog_expiries(figures.watchdog_expiries);
  out.torque_rate_limited_periods(figures.torque_rate_limited_periods);
}

}  // namespace scara::plant_node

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

JointVector torque_of(const msg::TorqueCommand& command) noexcept {
  JointVector torque;
  for (int j = 0; j < kJointCount; ++j) torque(j) = command.torque()[j];
  return torque;
}

void to_msg(const RunFigures& figures, std::int64_t send_time_ns, msg::Metrics& out) noexcept {
  out.seq(figures.periods);
  out.sim_time_s(figures.sim_time_s);
  out.send_time_ns(send_time_ns);
  out.final_report(figures.final_report);
  out.clock_mode(figures.clock == ClockMode::kLockstep ? 1 : 2);
  out.periods(figures.periods);
  out.deadline_misses(figures.deadline_misses);
  out.max_consecutive_misses(figures.max_consecutive_misses);
  out.last_miss_period(figures.last_miss_period);
  out.answered_after_longest_gap(figures.answered_after_longest_gap);
  out.rejected_non_finite(figures.rejected.non_finite);
  out.rejected_stale(figures.rejected.stale);
  out.rejected_unknown_controller(figures.rejected.unknown_controller);
  out.rejected_late(figures.rejected.late);
  out.rejected_out_of_range(figures.rejected.out_of_range);
  out.release_slips(figures.release_slips);
  out.slipped_periods(figures.slipped_periods);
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
}

}  // namespace scara::plant_node

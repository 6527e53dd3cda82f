#include "conversions.hpp"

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
  // 0 from a writer that does not measure (an older controller, a test's rogue): not a measurement.
  return command.compute_time_ns() > 0 ? command.compute_time_ns() : -1;
}

PlantFigures from_msg(const msg::Metrics& m) noexcept {
  PlantFigures f;
  f.clock_mode = m.clock_mode();
  f.periods = m.periods();
  f.deadline_misses = m.deadline_misses();
  f.max_consecutive_misses = m.max_consecutive_misses();
  f.last_miss_period = m.last_miss_period();
  f.answered_after_longest_gap = m.answered_after_longest_gap();
  f.rejected_non_finite = m.rejected_non_finite();
  f.rejected_stale = m.rejected_stale();
  f.rejected_unknown_controller = m.rejected_unknown_controller();
  f.rejected_late = m.rejected_late();
  f.rejected_out_of_range = m.rejected_out_of_range();
  f.release_slips = m.release_slips();
  f.slipped_periods = m.slipped_periods();
  f.diverged = m.diverged();
  f.diverged_at_s = m.diverged_at_s();
  f.safe_stop = m.safe_stop();
  f.plant_solver_fallbacks = m.plant_solver_fallbacks();
  f.latency_samples = m.latency_samples();
  f.latency_ns = {m.latency_p50_ns(), m.latency_p90_ns(), m.latency_p99_ns(), m.latency_p999_ns(), m.latency_max_ns()};
  return f;
}

}  // namespace scara::monitor_node

#include "scara/dds/run_figures_msg.hpp"

#include "scara/loop/arbiter.hpp"

namespace scara::dds {

static_assert(msg::MAX_ARBITRATION_EVENTS == loop::kMaxEvents,
              "the IDL's Metrics.events bound must be the arbiter's cap (idl/scara_msgs.idl)");
static_assert(msg::MAX_CONTROLLERS == loop::kMaxControllers,
              "the IDL's Metrics.compute bound must be the arbiter's (idl/scara_msgs.idl)");

namespace {

// Each scalar once: (the IDL field, the loop::RunFigures member). X(wire, member).
#define SCARA_METRICS_SCALARS(X)                                          \
  X(sim_time_s, sim_time_s)                                               \
  X(final_report, final_report)                                           \
  X(periods, periods)                                                     \
  X(deadline_misses, decisions.misses)                                    \
  X(max_consecutive_misses, decisions.max_consecutive_misses)             \
  X(last_miss_period, decisions.last_miss_period)                         \
  X(answered_after_longest_gap, answered_after_longest_gap)               \
  X(rejected_non_finite, decisions.rejected.non_finite)                   \
  X(rejected_stale, decisions.rejected.stale)                             \
  X(rejected_unknown_controller, decisions.rejected.unknown_controller)   \
  X(rejected_late, decisions.rejected.late)                               \
  X(rejected_out_of_range, decisions.rejected.out_of_range)               \
  X(diverged, diverged)                                                   \
  X(diverged_at_s, diverged_at_s)                                         \
  X(safe_stop, safe_stop)                                                 \
  X(plant_solver_fallbacks, plant_solver_fallbacks)                       \
  X(latency_samples, latency.samples)                                     \
  X(latency_p50_ns, latency.p50_ns)                                       \
  X(latency_p90_ns, latency.p90_ns)                                       \
  X(latency_p99_ns, latency.p99_ns)                                       \
  X(latency_p999_ns, latency.p999_ns)                                     \
  X(latency_max_ns, latency.max_ns)                                       \
  X(release_slips, release_slips)                                         \
  X(slipped_periods, slipped_periods)                                     \
  X(misses_host, miss_causes.host)                                        \
  X(misses_loop, miss_causes.loop)                                        \
  X(served_by_standby, decisions.served_by_standby)                       \
  X(promotion_requests, decisions.promotion_requests)                     \
  X(final_active_id, decisions.final_active_id)                           \
  X(hold_periods, decisions.command_loss.hold_periods)                    \
  X(ramp_periods, decisions.command_loss.ramp_periods)                    \
  X(held_periods, decisions.held_periods)                                 \
  X(ramped_periods, decisions.ramped_periods)                             \
  X(stopped_periods, decisions.stopped_periods)                           \
  X(waiting_periods, decisions.waiting_periods)                           \
  X(command_loss_stop_period, decisions.stop_period)                      \
  X(lockstep_watchdog_expiries, watchdog_expiries)                        \
  X(lockstep_state_resends, lockstep_state_resends)                       \
  X(slew_limited_periods, decisions.slew_limited_periods)                 \
  X(torque_rate_limited_periods, torque_rate_limited_periods)

// An event's scalars and its per-joint arrays, the same way (loop::ArbitrationEvent).
#define SCARA_EVENT_SCALARS(X)                                                                \
  X(period, period) X(from_id, from) X(to_id, to) X(torque_step, torque_step)                  \
  X(last_from_period, last_from_period) X(first_served_period, first_served_period)            \
  X(missed_periods, missed_periods) X(takeover_ns, takeover_ns) X(blend_periods, blend_periods) \
  X(before_samples, before_samples) X(switch_period, switch_period)                           \
  X(level_before_samples, level_before_samples) X(after_switch_samples, after_switch_samples) \
  X(level_settled_samples, level_settled_samples)
#define SCARA_COMPUTE_FIELDS(X) \
  X(samples, time.samples) X(p50_ns, time.p50_ns) X(p90_ns, time.p90_ns) X(p99_ns, time.p99_ns) \
  X(p999_ns, time.p999_ns) X(max_ns, time.max_ns)
#define SCARA_EVENT_JOINTS(X)                                                             \
  X(step) X(max_change_after) X(p99_change_before) X(level_p99_before) X(level_max_before) \
  X(max_change_after_switch) X(level_p99_settled) X(level_max_settled)

msg::ArbitrationRecord to_msg(const loop::ArbitrationEvent& e) {
  msg::ArbitrationRecord r;
  r.kind(static_cast<std::int32_t>(e.kind));
#define SCARA_TO_WIRE(wire, member) r.wire(e.member);
  SCARA_EVENT_SCALARS(SCARA_TO_WIRE)
#define SCARA_JOINTS_TO_WIRE(name) \
  for (int j = 0; j < kJointCount; ++j) r.name()[static_cast<std::size_t>(j)] = e.name(j);
  SCARA_EVENT_JOINTS(SCARA_JOINTS_TO_WIRE)
  return r;
}

loop::ArbitrationEvent from_msg(const msg::ArbitrationRecord& r) {
  loop::ArbitrationEvent e;
  e.kind = r.kind() == static_cast<std::int32_t>(loop::EventKind::kSwap) ? loop::EventKind::kSwap
                                                                        : loop::EventKind::kFailover;
#define SCARA_FROM_WIRE(wire, member) e.member = r.wire();
  SCARA_EVENT_SCALARS(SCARA_FROM_WIRE)
#define SCARA_JOINTS_FROM_WIRE(name) \
  for (int j = 0; j < kJointCount; ++j) e.name(j) = r.name()[static_cast<std::size_t>(j)];
  SCARA_EVENT_JOINTS(SCARA_JOINTS_FROM_WIRE)
  return e;
}

}  // namespace

void to_msg(const loop::RunFigures& f, std::int64_t send_time_ns, msg::Metrics& out) {
  out.seq(f.periods);
  out.send_time_ns(send_time_ns);
  out.clock_mode(static_cast<std::int32_t>(f.clock));
#define SCARA_METRICS_TO_WIRE(wire, member) out.wire(f.member);
  SCARA_METRICS_SCALARS(SCARA_METRICS_TO_WIRE)
  out.events().clear();
  for (const loop::ArbitrationEvent& e : f.decisions.events) out.events().push_back(to_msg(e));
  out.compute().clear();
  for (const loop::ComputeSummary& c : f.compute) {
    msg::ComputeTime t;
    t.controller_id(c.controller_id);
#define SCARA_COMPUTE_TO_WIRE(wire, member) t.wire(c.member);
    SCARA_COMPUTE_FIELDS(SCARA_COMPUTE_TO_WIRE)
    out.compute().push_back(t);
  }
}

loop::RunFigures from_msg(const msg::Metrics& m) {
  loop::RunFigures f;
  f.clock = static_cast<loop::RunClock>(m.clock_mode());
#define SCARA_METRICS_FROM_WIRE(wire, member) f.member = m.wire();
  SCARA_METRICS_SCALARS(SCARA_METRICS_FROM_WIRE)
  for (const msg::ArbitrationRecord& r : m.events()) f.decisions.events.push_back(from_msg(r));
  for (const msg::ComputeTime& t : m.compute()) {
    loop::ComputeSummary c;
    c.controller_id = t.controller_id();
#define SCARA_FROM_WIRE_COMPUTE(wire, member) c.member = t.wire();
    SCARA_COMPUTE_FIELDS(SCARA_FROM_WIRE_COMPUTE)
    f.compute.push_back(c);
  }
  return f;
}

#undef SCARA_METRICS_SCALARS
#undef SCARA_METRICS_TO_WIRE
#undef SCARA_METRICS_FROM_WIRE
#undef SCARA_EVENT_SCALARS
#undef SCARA_EVENT_JOINTS
#undef SCARA_COMPUTE_FIELDS
#undef SCARA_COMPUTE_TO_WIRE
#undef SCARA_FROM_WIRE_COMPUTE
#undef SCARA_TO_WIRE
#undef SCARA_FROM_WIRE
#undef SCARA_JOINTS_TO_WIRE
#undef SCARA_JOINTS_FROM_WIRE

}  // namespace scara::dds

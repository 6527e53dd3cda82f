#pragma once
/// When the plant releases each period: the realtime clock's absolute schedule and lockstep's
/// flow-control gate. Pure: "now" is an input, never read here (Drake's simulator keeps time in
/// one place; this keeps the schedule testable with made-up times, slips included).
///
/// Realtime: period k is released at r_k = t0 + k·T on CLOCK_MONOTONIC (absolute, so jitter
/// never accumulates). The plant sleeps until r_k − wake_early and spins to r_k. A plant that
/// itself wakes more than S = slip_after_periods periods after r_k (it was stopped, or the host
/// did not schedule it) does not run the overdue periods back to back — the controllers could not
/// answer such a burst in time and the held torques would make the arm diverge. It re-anchors
/// instead: with late = now − r_k and m = ⌊late / T⌋ skipped periods, t0 ← t0 + m·T. Simulated time
/// is unaffected (period k is still t = kT); the m wall-clock periods were periods the arm was not
/// controlled, and each counts as one slipped period.
///
/// Lockstep: no clock at all. Period k may open only while the monitor has recorded enough rows:
/// k ≤ W or rows + W ≥ k (W = loop.lockstep_monitor_window), so the monitor, which must record
/// every period, never falls further behind than the writers' histories hold.

#include <cstdint>

namespace scara::loop {

class RealtimeSchedule {
 public:
  /// period_ns > 0; 0 ≤ wake_early_ns < period_ns; slip_after_periods ≥ 0 (0: never re-anchor).
  /// Throws std::invalid_argument naming the parameter.
  RealtimeSchedule(std::int64_t period_ns, std::int64_t wake_early_ns, int slip_after_periods, std::int64_t t0_ns);

  std::int64_t release_ns(std::int64_t period) const noexcept { return t0_ns_ + period * period_ns_; }
  /// When to stop sleeping for `period` (then spin to its release).
  std::int64_t wake_ns(std::int64_t period) const noexcept { return release_ns(period) - wake_early_ns_; }
  /// Absolute deadline of `period`'s command: r_k + fraction·T.
  std::int64_t deadline_ns(std::int64_t period, double fraction) const noexcept;

  struct Wake {
    std::int64_t release_ns = 0;       ///< the (possibly re-anchored) release of the period
    std::int64_t late_ns = 0;          ///< now − release before any re-anchoring
    std::int64_t skipped_periods = 0;  ///< > 0: this wake re-anchored the schedule by that many periods
  };
  /// The loop woke for `period` at `now_ns`: re-anchors if it is more than S periods late.
  Wake woke(std::int64_t period, std::int64_t now_ns) noexcept;

  std::uint64_t slips() const noexcept { return slips_; }
  std::uint64_t slipped_periods() const noexcept { return slipped_periods_; }
  std::int64_t period_ns() const noexcept { return period_ns_; }

 private:
  std::int64_t period_ns_;
  std::int64_t wake_early_ns_;
  std::int64_t slip_ns_;  // 0: never
  std::int64_t t0_ns_;
  std::uint64_t slips_ = 0, slipped_periods_ = 0;
};

/// Lockstep flow control: may period `period` open, with `monitor_rows` rows recorded and window W?
/// The window counts the state samples ahead of the monitor: one per period, plus `resent`, the
/// re-sends of periods ≥ monitor_rows (loop/lockstep_resend.hpp), which take history slots too.
/// Always true when there is no monitor to wait for (window 0 means "no gate").
constexpr bool lockstep_may_open(std::uint64_t period, std::uint64_t monitor_rows, std::uint64_t window,
                                 std::uint64_t resent = 0) noexcept {
  return window == 0 || period + resent <= window || monitor_rows + window >= period + resent;
}

}  // namespace scara::loop

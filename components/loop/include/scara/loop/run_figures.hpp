#pragma once
/// The plant's authoritative figures of a run: the decision record (arbiter, command-loss policy)
/// plus what the plant itself counted. Defined once: the plant fills it (PlantNode::run, or the
/// in-process loop's result), the IDL's Metrics carries exactly these fields
/// (scara/dds/run_figures_msg.hpp converts both ways from one field list), and report.json writes
/// them with one function (scara/monitor/report.hpp add_run_figures).

#include <cstdint>
#include <vector>

#include "scara/loop/decision_record.hpp"
#include "scara/loop/miss_cause.hpp"

namespace scara::loop {

/// Which clock drove the run; the IDL's Metrics.clock_mode uses the same numbers.
enum class RunClock : std::int32_t { kInProcess = 0, kLockstep = 1, kRealtime = 2 };

/// Nearest-rank percentiles of the plant's loop latency (state sent → command received).
struct LatencySummary {
  std::uint64_t samples = 0;
  std::int64_t p50_ns = 0, p90_ns = 0, p99_ns = 0, p999_ns = 0, max_ns = 0;
};

/// One controller's update() times over the commands the plant accepted from it (the time each
/// command carried; nearest rank on 0.1 µs bins, max exact). The plant gathers them: it receives
/// every command anyway, so no observer has to read the command topic (docs/dds.md).
struct ComputeSummary {
  std::int32_t controller_id = -1;
  LatencySummary time;
};

struct RunFigures {
  bool final_report = true;
  RunClock clock = RunClock::kLockstep;
  std::uint64_t periods = 0;
  double sim_time_s = 0.0;
  DecisionRecord decisions;                       ///< the arbiter's and the command-loss policy's figures
  std::uint64_t answered_after_longest_gap = 0;   ///< recovery: periods answered after the longest run of misses
  bool diverged = false;
  double diverged_at_s = 0.0;
  bool safe_stop = false;                         ///< the plant stopped applying torque (diverged or latched stop)
  std::uint64_t plant_solver_fallbacks = 0;       ///< ScaraPlant::fallback_steps()
  std::uint64_t torque_rate_limited_periods = 0;  ///< ScaraPlant::rate_limited_periods()
  // Only a clock has these (docs/report-schema.md "Keys only a clock has").
  std::uint64_t release_slips = 0;     ///< realtime re-anchorings of the schedule
  std::uint64_t slipped_periods = 0;   ///< wall-clock periods they skipped
  MissCauseCounts miss_causes;         ///< decisions.misses by cause: the host or the loop
  std::uint64_t watchdog_expiries = 0; ///< lockstep: periods a launched controller left unanswered for the watchdog
  std::uint64_t lockstep_state_resends = 0; ///< lockstep: states written again while an answer was missing (loop/lockstep_resend.hpp)
  LatencySummary latency;
  std::vector<ComputeSummary> compute;  ///< per controller that answered, in arbiter slot order
  // The plant process's own ending (not on the wire).
  bool interrupted = false;       ///< stopped by a signal before the last period
  bool controller_silent = false; ///< the lockstep watchdog fired
};

}  // namespace scara::loop

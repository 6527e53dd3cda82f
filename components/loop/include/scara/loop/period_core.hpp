#pragma once
/// The loop's period, written once. Both drivers, the in-process loop (scara/inproc/closed_loop.hpp)
/// and the plant node (components/nodes/plant), run one PeriodCore; they differ only in how the
/// answers arrive (function calls, or DDS samples before a deadline or the lockstep watchdog):
///
///   open(k):   every promotion scheduled for k is asked (a swap's J + S, ScheduledPromotion),
///              then the arbiter opens k: a pending promotion takes effect (loop::Arbiter)
///   offer(a):  an answer, to k or late (counted late or stale); the driver decides when it arrived
///   close():   arbiter closes k → the answer applied, or none               (loop::Arbiter)
///              command loss: applied, held, ramped or stopped → τ_k         (loop::CommandLossPolicy)
///              the arbiter learns τ_k (slew limit, smoothness windows); τ_k is remembered: state
///              k + 1 carries it (JointState.applied_torque, the laws' tracking mode)
///              brakes follow the command-loss mode (closed while waiting and once stopped)
///              the plant integrates over [t_k, t_k + T] holding τ_k;  diverged → the run ends
///
/// Pure: Eigen and std only, no clock reads (the state's send time is an input), no allocation
/// after construction (`ctest -R PeriodCore` counts).

#include <cstdint>
#include <vector>

#include "scara/common/types.hpp"
#include "scara/loop/arbiter.hpp"
#include "scara/loop/command_loss.hpp"
#include "scara/loop/decision_record.hpp"
#include "scara/loop/fault_schedule.hpp"
#include "scara/plant/plant.hpp"

namespace scara::loop {

/// A promotion asked before `period` opens (a scheduled swap's J + S, or a swapped-in
/// controller's `promote_at` in-process).
struct ScheduledPromotion {
  std::int64_t period = 0;
  std::int32_t controller_id = -1;
};

/// Everything the period decides with.
struct PeriodParameters {
  ArbiterParameters arbiter;
  CommandLossParameters command_loss;
  FaultSchedule faults;  ///< which controller answers which period (the drivers consult it)
  std::vector<ScheduledPromotion> promotions;
  double period_s = 0.001;  ///< T
};

/// What one period decided.
struct PeriodOutcome {
  std::int64_t period = -1;
  double time_s = 0.0;            ///< t_k = k T
  JointState state;               ///< state k: what the answers were computed from (before the step)
  PeriodDecision decision;        ///< the arbiter's
  CommandLossPolicy::Output applied;  ///< τ_k as the plant holds it over the period (before saturation)
  std::int32_t opened_with = -1;  ///< the active when k opened
  std::int32_t active_after = -1; ///< the active for k + 1
  bool diverged = false;          ///< the step left the plant non-finite: the run ends (safe stop)

  /// The arbiter failed over while closing k.
  bool failed_over() const noexcept { return active_after != opened_with; }
  /// Whose answer τ_k is; −1 when the command-loss policy held, ramped or stopped.
  std::int32_t applied_controller_id() const noexcept {
    return applied.mode == CommandMode::kApplied ? decision.controller_id : -1;
  }
};

/// k = round(duration / T): the number of periods of a run.
std::int64_t period_count(double duration_s, double period_s);

/// The arm's brakes follow the command-loss mode: closed while waiting for the first command and
/// once the stop has latched, open otherwise.
void apply_brakes(ScaraPlant& plant, CommandMode mode) noexcept;

/// One run's periods over a plant the caller owns. Throws std::invalid_argument on inconsistent
/// parameters (naming them), from the arbiter and the command-loss policy, and for a scheduled
/// promotion of an id the arbiter does not accept.
class PeriodCore {
 public:
  PeriodCore(ScaraPlant& plant, PeriodParameters parameters);

  /// A new run from `initial`: the arbiter, the command-loss policy and the plant start over.
  void reset(const JointState& initial);
  /// An operator's request (PromotionRequest); pending in the arbiter until a period opens.
  void request_promotion(std::int32_t controller_id) noexcept { arbiter_.request_promotion(controller_id); }
  /// Opens k (see the sequence above). True when a pending promotion took effect.
  bool open(std::int64_t period, std::int64_t state_send_ns) noexcept;
  /// An answer, to the open period or an earlier one.
  Verdict offer(const Answer& answer) noexcept { return arbiter_.offer(answer); }
  /// Closes the open period, applies τ_k and steps the plant (see the sequence above).
  const PeriodOutcome& close() noexcept;
  /// The run is over: windows still open are measured; the record of every decision.
  DecisionRecord finish();

  const JointState& state() const noexcept { return plant_.state(); }
  /// τ_{k−1}: the torque applied over the last closed period (zero before the first).
  const JointVector& last_applied() const noexcept { return last_applied_; }
  const Arbiter& arbiter() const noexcept { return arbiter_; }
  const CommandLossPolicy& command_loss() const noexcept { return command_loss_; }
  const FaultSchedule& faults() const noexcept { return parameters_.faults; }
  const ScaraPlant& plant() const noexcept { return plant_; }

 private:
  ScaraPlant& plant_;
  PeriodParameters parameters_;
  Arbiter arbiter_;
  CommandLossPolicy command_loss_;
  JointVector last_applied_ = JointVector::Zero();
  PeriodOutcome outcome_;
};

}  // namespace scara::loop

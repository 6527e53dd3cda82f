#pragma once
/// The in-process closed loop: trajgen, controllers, plant and metrics cores joined by plain
/// function calls, no middleware. It defines the loop's semantics that the distributed lockstep
/// mode reproduces to the last bit (faults, standbys and swaps included):
///
/// It drives the one period core (scara/loop/period_core.hpp), as the plant node does:
///
///   for k = 0 … N−1, t_k = k T:
///     state_k = plant state;  ref_k = x_1d(t_k)
///     core.open(k) (a promotion scheduled for k is asked, a pending one takes effect); answers
///         to k − 1 held back by a late fault are offered now (they can only be counted late or stale)
///     every controller i that has joined and runs at k (loop::FaultSchedule):
///         tracking mode: if i answered k − 1 and τ_{k−1} ≠ τ_i,k−1, controller_i.track(τ_{k−1})
///         (TrackingMemory; over DDS state k carries τ_{k−1})
///         τ_i,k = controller_i.update(t_k, state_k, ref_k)       (non-finite under a nan fault)
///     core.offer every τ_i,k in id order (not those held back by a late fault); core.close():
///         the arbiter's answer or none, command loss → τ_k, brakes, the plant's step
///     metrics += |q_k − q_d(t_k)|
///
/// The same core decides in scara_plant; only the arrival of the answers differs.

#include <cstdint>
#include <functional>
#include <span>
#include <string>
#include <vector>

#include "scara/controller/tracking_controller.hpp"
#include "scara/loop/arbiter.hpp"
#include "scara/loop/command_loss.hpp"
#include "scara/loop/decision_record.hpp"
#include "scara/loop/fault_schedule.hpp"
#include "scara/loop/period_core.hpp"
#include "scara/monitor/tracking_metrics.hpp"
#include "scara/plant/plant.hpp"
#include "scara/scenario/scenario.hpp"
#include "scara/trajgen/trajectory.hpp"

namespace scara {

struct LoopSample {
  std::int64_t period = 0;
  double time_s = 0.0;
  const JointState* state = nullptr;
  const JointReference* reference = nullptr;
  const JointVector* torque = nullptr;  ///< as applied (arbiter + command-loss policy); the plant saturates it
  std::int32_t controller_id = -1;      ///< whose answer was applied; −1: none
  loop::CommandMode mode = loop::CommandMode::kApplied;
};

/// One controller of the loop.
struct LoopController {
  std::int32_t id = 1;
  TrackingController* controller = nullptr;
  std::int64_t first_period = 0;  ///< answers from this period on (a swapped-in controller joins late)
  std::int64_t promote_at = -1;   ///< asks for promotion before this period opens (−1: never)
};

/// Everything the loop decides with.
struct LoopDecisions {
  loop::ArbiterParameters arbiter;
  loop::CommandLossParameters command_loss;
  loop::FaultSchedule faults;
};

struct LoopResult {
  TrackingMetrics metrics;
  ControlEffort effort;  ///< of the applied torque, period by period (the trace's tau)
  std::int64_t periods = 0;
  bool diverged = false;
  double diverged_at_s = 0.0;
  double adaptive_weight_norm = 0.0;  ///< of the last answer applied (as the monitor reports over DDS)
  loop::DecisionRecord decisions;  ///< the same record scara_plant publishes
};

/// The number of periods of a run, and the brakes' rule: both live with the period core.
using loop::apply_brakes;
using loop::period_count;

/// N controllers, arbitrated, with faults. Throws std::invalid_argument on inconsistent input
/// (no controller, an id the arbiter does not accept).
LoopResult run_closed_loop(ScaraPlant& plant, std::span<const LoopController> controllers,
                           const LoopDecisions& decisions, const TrajectoryGenerator& trajectory,
                           const JointState& initial_state, double period_s, std::int64_t periods,
                           const std::function<void(const LoopSample&)>& observer = {});

/// The scenario's `loop:` section (failover, standby eligibility, torque bound, command loss) for
/// a run of `controllers` (standby priority in id order; the first is active at period 0), and
/// `faults`, checked against their ids. Throws std::invalid_argument naming the input and the rule.
LoopDecisions make_loop_decisions(const Scenario& scenario, std::span<const LoopController> controllers,
                                  loop::FaultSchedule faults = {});

/// One controller (id 1), no faults, the scenario's loop decisions, initial state and control
/// period: the paper's loop.
LoopResult run_closed_loop(ScaraPlant& plant, TrackingController& controller,
                           const TrajectoryGenerator& trajectory, const Scenario& scenario, std::int64_t periods,
                           const std::function<void(const LoopSample&)>& observer = {});

}  // namespace scara

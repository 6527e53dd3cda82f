#include "scara/inproc/closed_loop.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "scara/controller/tracking_memory.hpp"
#include "scara/scenario/factory.hpp"

namespace scara {

void apply_brakes(ScaraPlant& plant, loop::CommandMode mode) noexcept {
  const bool closed = mode == loop::CommandMode::kStopped || mode == loop::CommandMode::kWaiting;
  if (closed && !plant.braked()) plant.engage_brakes();
  if (!closed && plant.braked()) plant.release_brakes();
}

std::int64_t period_count(double duration_s, double period_s) {
  return static_cast<std::int64_t>(std::llround(duration_s / period_s));
}

LoopResult run_closed_loop(ScaraPlant& plant, std::span<const LoopController> controllers,
                           const LoopDecisions& decisions, const TrajectoryGenerator& trajectory,
                           const JointState& initial_state, double period_s, std::int64_t periods,
                           const std::function<void(const LoopSample&)>& observer) {
  if (controllers.empty()) throw std::invalid_argument("the loop needs at least one controller");
  loop::Arbiter arbiter(decisions.arbiter);
  loop::CommandLossPolicy command_loss(decisions.command_loss);
  for (const LoopController& c : controllers) {
    if (c.controller == nullptr) throw std::invalid_argument("controller id " + std::to_string(c.id) + ": missing");
    if (!arbiter.accepts(c.id)) {
      throw std::invalid_argument("controller id " + std::to_string(c.id) + " is not an accepted controller id");
    }
    c.controller->reset();
  }
  const loop::FaultSchedule& faults = decisions.faults;
  // Per controller: its last answer (tracking mode) and an answer held back by a late fault.
  std::vector<TrackingMemory> memory(controllers.size());
  std::vector<loop::Answer> held(controllers.size());
  std::vector<char> holding(controllers.size(), 0);
  JointVector previous_applied = JointVector::Zero();  // the torque applied over k − 1
  LoopResult result;
  plant.reset(initial_state);
  for (std::int64_t k = 0; k < periods; ++k) {
    const double t = static_cast<double>(k) * period_s;
    const JointState& state = plant.state();
    const JointReference reference = trajectory.sample(t);
    for (const LoopController& c : controllers) {
      if (c.promote_at == k) arbiter.request_promotion(c.id);
    }
    arbiter.open_period(k, 0);
    // Answers held back by a late fault arrive now, after their period closed (as the plant
    // receives them over DDS: the controller sends one when the next state reaches it).
    for (std::size_t i = 0; i < controllers.size(); ++i) {
      if (holding[i]) arbiter.offer(held[i]);
      holding[i] = 0;
    }
    for (std::size_t i = 0; i < controllers.size(); ++i) {
      const LoopController& c = controllers[i];
      if (k < c.first_period || !faults.runs(c.id, k)) continue;
      // Tracking mode: the law is told what was applied over k − 1 if that was not its answer.
      memory[i].applied(*c.controller, k - 1, previous_applied);
      loop::Answer answer{c.id, static_cast<std::uint64_t>(k), c.controller->update(t, state, reference), 0,
                          c.controller->adaptive_weight_norm()};
      memory[i].answered(k, answer.torque);
      if (faults.non_finite(c.id, k)) answer.torque.setConstant(std::numeric_limits<double>::quiet_NaN());
      if (faults.late(c.id, k)) {
        held[i] = answer;
        holding[i] = 1;
        continue;
      }
      arbiter.offer(answer);
    }
    const loop::PeriodDecision decision = arbiter.close_period();
    const loop::CommandLossPolicy::Output applied =
        command_loss.on_period(k, decision.controller_id >= 0 ? &decision.torque : nullptr);
    arbiter.applied(applied.torque);
    previous_applied = applied.torque;
    if (applied.mode == loop::CommandMode::kApplied) result.adaptive_weight_norm = decision.adaptive_weight_norm;
    result.metrics.add(state.position - reference.position, period_s);
    result.effort.add(applied.torque, period_s);
    result.periods = k + 1;
    if (observer) {
      observer(LoopSample{k, t, &state, &reference, &applied.torque,
                          applied.mode == loop::CommandMode::kApplied ? decision.controller_id : -1, applied.mode});
    }
    apply_brakes(plant, applied.mode);
    plant.step(applied.torque, period_s);
    if (plant.diverged()) {
      result.diverged = true;
      result.diverged_at_s = t + period_s;
      break;
    }
  }
  arbiter.finish();
  result.decisions = loop::record_of(arbiter, command_loss);
  return result;
}

LoopDecisions make_loop_decisions(const Scenario& scenario, std::span<const LoopController> controllers,
                                  loop::FaultSchedule faults) {
  if (controllers.empty()) throw std::invalid_argument("the loop needs at least one controller");
  std::vector<std::int32_t> ids;
  for (const LoopController& c : controllers) ids.push_back(c.id);
  faults.check_controllers(ids);
  return LoopDecisions{make_arbiter_parameters(scenario, std::move(ids), controllers.front().id),
                       scenario.loop.command_loss, std::move(faults)};
}

LoopResult run_closed_loop(ScaraPlant& plant, TrackingController& controller,
                           const TrajectoryGenerator& trajectory, const Scenario& scenario, std::int64_t periods,
                           const std::function<void(const LoopSample&)>& observer) {
  const LoopController only{1, &controller, 0, -1};
  const std::span<const LoopController> controllers(&only, 1);
  return run_closed_loop(plant, controllers, make_loop_decisions(scenario, controllers), trajectory,
                         scenario.initial_state, scenario.control_period_s, periods, observer);
}

}  // namespace scara

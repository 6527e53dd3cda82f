#include "scara/inproc/closed_loop.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "scara/controller/tracking_memory.hpp"
#include "scara/scenario/factory.hpp"

namespace scara {

namespace {

loop::PeriodParameters period_parameters(std::span<const LoopController> controllers, const LoopDecisions& decisions,
                                         double period_s) {
  loop::PeriodParameters p{decisions.arbiter, decisions.command_loss, decisions.faults, {}, period_s};
  for (const LoopController& c : controllers) {
    if (c.promote_at >= 0) p.promotions.push_back({c.promote_at, c.id});
  }
  return p;
}

}  // namespace

LoopResult run_closed_loop(ScaraPlant& plant, std::span<const LoopController> controllers,
                           const LoopDecisions& decisions, const TrajectoryGenerator& trajectory,
                           const JointState& initial_state, double period_s, std::int64_t periods,
                           const std::function<void(const LoopSample&)>& observer) {
  if (controllers.empty()) throw std::invalid_argument("the loop needs at least one controller");
  loop::PeriodCore core(plant, period_parameters(controllers, decisions, period_s));
  for (const LoopController& c : controllers) {
    if (c.controller == nullptr) throw std::invalid_argument("controller id " + std::to_string(c.id) + ": missing");
    if (!core.arbiter().accepts(c.id)) {
      throw std::invalid_argument("controller id " + std::to_string(c.id) + " is not an accepted controller id");
    }
    c.controller->reset();
  }
  const loop::FaultSchedule& faults = core.faults();
  // Per controller: its last answer (tracking mode) and an answer held back by a late fault.
  std::vector<TrackingMemory> memory(controllers.size());
  std::vector<loop::Answer> held(controllers.size());
  std::vector<char> holding(controllers.size(), 0);
  LoopResult result;
  core.reset(initial_state);
  for (std::int64_t k = 0; k < periods; ++k) {
    const double t = static_cast<double>(k) * period_s;
    const JointState& state = core.state();
    const JointReference reference = trajectory.sample(t);
    core.open(k, 0);
    // Answers held back by a late fault arrive now, after their period closed (as the plant
    // receives them over DDS: the controller sends one when the next state reaches it).
    for (std::size_t i = 0; i < controllers.size(); ++i) {
      if (holding[i]) core.offer(held[i]);
      holding[i] = 0;
    }
    for (std::size_t i = 0; i < controllers.size(); ++i) {
      const LoopController& c = controllers[i];
      if (k < c.first_period || !faults.runs(c.id, k)) continue;
      // Tracking mode: the law is told what was applied over k − 1 if that was not its answer.
      memory[i].applied(*c.controller, k - 1, core.last_applied());
      loop::Answer answer{c.id, static_cast<std::uint64_t>(k), c.controller->update(t, state, reference), 0,
                          c.controller->adaptive_weight_norm()};
      memory[i].answered(k, answer.torque);
      if (faults.non_finite(c.id, k)) answer.torque.setConstant(std::numeric_limits<double>::quiet_NaN());
      if (faults.late(c.id, k)) {
        held[i] = answer;
        holding[i] = 1;
        continue;
      }
      core.offer(answer);
    }
    const loop::PeriodOutcome& o = core.close();
    if (o.applied.mode == loop::CommandMode::kApplied) result.adaptive_weight_norm = o.decision.adaptive_weight_norm;
    result.metrics.add(o.state.position - reference.position, period_s);
    result.effort.add(o.applied.torque, period_s);
    result.periods = k + 1;
    if (observer) {
      observer(LoopSample{k, t, &o.state, &reference, &o.applied.torque, o.applied_controller_id(), o.applied.mode});
    }
    if (o.diverged) {
      result.diverged = true;
      result.diverged_at_s = t + period_s;
      break;
    }
  }
  result.decisions = core.finish();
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

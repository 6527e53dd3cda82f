#include "scara/inproc/closed_loop.hpp"

#include <cmath>

namespace scara {

std::int64_t period_count(double duration_s, double period_s) {
  return static_cast<std::int64_t>(std::llround(duration_s / period_s));
}

LoopResult run_closed_loop(ScaraPlant& plant, TrackingController& controller,
                           const TrajectoryGenerator& trajectory, const JointState& initial_state,
                           double period_s, std::int64_t periods,
                           const std::function<void(const LoopSample&)>& observer) {
  LoopResult result;
  plant.reset(initial_state);
  controller.reset();
  for (std::int64_t k = 0; k < periods; ++k) {
    const double t = static_cast<double>(k) * period_s;
    const JointState& state = plant.state();
    const JointReference reference = trajectory.sample(t);
    const JointVector torque = controller.update(t, state, reference);
    result.metrics.add(state.position - reference.position, period_s);
    result.periods = k + 1;
    if (observer) observer(LoopSample{k, t, &state, &reference, &torque});
    plant.step(torque, period_s);
    if (plant.diverged()) {
      result.diverged = true;
      result.diverged_at_s = t + period_s;
      break;
    }
  }
  return result;
}

}  // namespace scara

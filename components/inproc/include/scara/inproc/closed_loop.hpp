#pragma once
// The in-process closed loop: trajgen, controller, plant and metrics cores joined by plain
// function calls, no middleware. It defines the loop's semantics that the distributed
// lockstep mode reproduces exactly:
//
//   for k = 0 … N−1, t_k = k T:
//     state_k = plant state;  ref_k = x_1d(t_k);  τ_k = controller.update(t_k, state_k, ref_k)
//     metrics += |q_k − q_d(t_k)|;  plant integrates over [t_k, t_k + T] holding τ_k.

#include <cstdint>
#include <functional>

#include "scara/controller/tracking_controller.hpp"
#include "scara/monitor/tracking_metrics.hpp"
#include "scara/plant/plant.hpp"
#include "scara/trajgen/trajectory.hpp"

namespace scara {

struct LoopSample {
  std::int64_t period = 0;
  double time_s = 0.0;
  const JointState* state = nullptr;
  const JointReference* reference = nullptr;
  const JointVector* torque = nullptr;  // as commanded; the plant saturates it
};

struct LoopResult {
  TrackingMetrics metrics;
  std::int64_t periods = 0;
  bool diverged = false;
  double diverged_at_s = 0.0;
};

std::int64_t period_count(double duration_s, double period_s);

LoopResult run_closed_loop(ScaraPlant& plant, TrackingController& controller,
                           const TrajectoryGenerator& trajectory, const JointState& initial_state,
                           double period_s, std::int64_t periods,
                           const std::function<void(const LoopSample&)>& observer = {});

}  // namespace scara

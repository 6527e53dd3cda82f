#pragma once
// The one interface every joint-space tracking controller implements (after ros2_control's
// ControllerInterface): configure once off the real-time path, reset before a run, then call
// update once per control period. update() is the real-time path: it allocates nothing, logs
// nothing, takes no lock and throws nothing. Controllers never see the middleware.

#include <string_view>

#include "scara/common/types.hpp"

namespace scara {

class TrackingController {
 public:
  virtual ~TrackingController() = default;

  // Prepares workspaces for the control period T [s]. Throws std::invalid_argument if T ≤ 0.
  virtual void configure(double control_period_s) = 0;
  // Forgets all internal state (filters, adaptive weights) as at the start of a run.
  virtual void reset() noexcept = 0;
  // The torque to hold over the next period, for the state measured at `time_s`.
  virtual JointVector update(double time_s, const JointState& state,
                             const JointReference& reference) noexcept = 0;

  virtual std::string_view kind() const noexcept = 0;
  // ‖ϕ‖ of an adaptive controller's weights; 0 for a controller that has none.
  virtual double adaptive_weight_norm() const noexcept { return 0.0; }
};

}  // namespace scara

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
  /// Tracking mode (bumpless transfer; the conditioning technique of Hanus, Kinnaert & Henrotte,
  /// 1987): the plant held `applied` over the period of the last update(), not this law's answer
  /// (it was a standby, its answer came late, a blend or a limiter shaped it). The law conditions
  /// its state as if that update() had returned `applied`, so its next answer continues from the
  /// torque the arm really got instead of from the one it asked for. Called at most once between
  /// two update()s, and only when `applied` differs from the last answer (TrackingMemory), so a
  /// law whose answers are applied is never touched. Real-time path: no allocation, no lock.
  /// Each law's rule and equation: docs/controllers.md "Tracking mode".
  virtual void track(const JointVector& applied) noexcept = 0;

  virtual std::string_view kind() const noexcept = 0;
  // ‖ϕ‖ of an adaptive controller's weights; 0 for a controller that has none.
  virtual double adaptive_weight_norm() const noexcept { return 0.0; }
};

}  // namespace scara

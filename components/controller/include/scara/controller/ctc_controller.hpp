#pragma once
/// Computed-torque control (inverse dynamics with PD on the tracking error), the textbook
/// baseline the paper's DSC and FADSC are compared with (Craig, *Introduction to Robotics*, §10.5;
/// Siciliano et al., *Robotics*, §8.5.2):
///
///   e   = q_d − q,   ė = q̇_d − q̇
///   v   = q̈_d + K_d ė + K_p e
///   τ   = M̂(q) v + Ĉ(q, q̇) q̇ + Ĝ(q)
///
/// With the exact model the closed loop is ë + K_d ė + K_p e = 0 on every joint: K_p = ω², K_d =
/// 2ζω place both poles at −ω for ζ = 1. M̂, Ĉ, Ĝ are the scenario's nominal model (DSC's: the
/// paper's rigid body plus any declared drive inertia); the plant's ΔM, ΔC, ΔG and friction are
/// unknown to it and show up as a steady error of about (disturbance) / (M̂ K_p). CTC has no
/// internal state of its own, so a swap onto it needs no settling; its only state is the tracking
/// bias (TrackingBias, docs/controllers.md "Tracking mode"), zero unless it was conditioned.

#include <optional>
#include <string>

#include "scara/controller/tracking_bias.hpp"
#include "scara/controller/tracking_controller.hpp"
#include "scara/model/scara_model.hpp"

namespace scara {

struct CtcParameters {
  JointVector proportional_gain = JointVector::Constant(40000.0); ///< K_p > 0 [1/s²], per joint
  JointVector derivative_gain = JointVector::Constant(400.0);    ///< K_d > 0 [1/s], per joint
  ScaraParameters nominal_model;
  double tracking_time_constant = 0.2;                            ///< T_b [s] of the tracking bias
};

/// The rule broken, or nullopt. K_d T < 2 is required: the discretised (zero-order hold) error
/// dynamics of ë + K_d ė = 0 have the pole 1 − K_d T, unstable beyond 2.
std::optional<std::string> validate(const CtcParameters& parameters, double control_period_s);

class CtcController final : public TrackingController {
 public:
  explicit CtcController(CtcParameters parameters);  ///< throws std::invalid_argument

  void configure(double control_period_s) override;
  void reset() noexcept override { bias_.reset(); }
  JointVector update(double time_s, const JointState& state,
                     const JointReference& reference) noexcept override;
  void track(const JointVector& applied) noexcept override { bias_.condition(applied); }
  std::string_view kind() const noexcept override { return "ctc"; }

 private:
  CtcParameters parameters_;
  TrackingBias bias_;
  bool configured_ = false;
};

}  // namespace scara

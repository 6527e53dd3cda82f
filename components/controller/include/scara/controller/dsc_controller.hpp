#pragma once
// Model-based dynamic surface controller, eq. 23:
//
//   τ = −c2 S2 − S1 − ξ + G(q) + C(q, q̇) α1 + M(q) α̇1
//
// with S1, S2, ξ, α1, α̇1 from the first-order filter of eq. 19 (SurfaceFilter). M, C, G are the
// controller's nominal model: the paper's rigid body plus any drive inertia the scenario
// declares, without the plant's ΔM, ΔC, ΔG and friction, which DSC cannot know.
//
// Tracking mode (docs/controllers.md "Tracking mode"): a bias b on the output (TrackingBias),
// conditioned so that a standby's answer continues from the applied torque, released with the time
// constant T_b once applied. The filter α1 (eq. 19) is driven by the measured state and the
// reference only, so it cannot wind up; conditioning it instead is ill-posed here, since
// ∂τ/∂α1 = (c2 − 1) I + C − M/u is nearly singular on joint 2 of the default arm.

#include <optional>
#include <string>

#include "scara/controller/surface_filter.hpp"
#include "scara/controller/tracking_bias.hpp"
#include "scara/controller/tracking_controller.hpp"
#include "scara/model/scara_model.hpp"

namespace scara {

struct DscParameters {
  double first_surface_gain = 1.0;      // c1 > 0
  double second_surface_gain = 50.0;    // c2 > 0
  double filter_time_constant = 0.01;   // u, 0 < u < 2/3 (condition after eq. 28)
  ScaraParameters nominal_model;
  double tracking_time_constant = 0.2;  // T_b [s]: how fast a tracked bias fades once applied
};

std::optional<std::string> validate(const DscParameters& parameters);

class DscController final : public TrackingController {
 public:
  explicit DscController(DscParameters parameters);  // throws std::invalid_argument

  void configure(double control_period_s) override;
  void reset() noexcept override;
  JointVector update(double time_s, const JointState& state,
                     const JointReference& reference) noexcept override;
  void track(const JointVector& applied) noexcept override { bias_.condition(applied); }
  std::string_view kind() const noexcept override { return "dsc"; }

 private:
  DscParameters parameters_;
  SurfaceFilter filter_;
  TrackingBias bias_;
  bool configured_ = false;
};

}  // namespace scara

#pragma once
// Model-based dynamic surface controller, eq. 23:
//
//   τ = −c2 S2 − S1 − ξ + G(q) + C(q, q̇) α1 + M(q) α̇1
//
// with S1, S2, ξ, α1, α̇1 from the first-order filter of eq. 19 (SurfaceFilter). M, C, G are the
// controller's nominal model: the paper's rigid body plus any drive inertia the scenario
// declares, without the plant's ΔM, ΔC, ΔG and friction, which DSC cannot know.

#include <optional>
#include <string>

#include "scara/controller/surface_filter.hpp"
#include "scara/controller/tracking_controller.hpp"
#include "scara/model/scara_model.hpp"

namespace scara {

struct DscParameters {
  double first_surface_gain = 1.0;      // c1 > 0
  double second_surface_gain = 50.0;    // c2 > 0
  double filter_time_constant = 0.01;   // u, 0 < u < 2/3 (condition after eq. 28)
  ScaraParameters nominal_model;
};

std::optional<std::string> validate(const DscParameters& parameters);

class DscController final : public TrackingController {
 public:
  explicit DscController(DscParameters parameters);  // throws std::invalid_argument

  void configure(double control_period_s) override;
  void reset() noexcept override;
  JointVector update(double time_s, const JointState& state,
                     const JointReference& reference) noexcept override;
  std::string_view kind() const noexcept override { return "dsc"; }

 private:
  DscParameters parameters_;
  SurfaceFilter filter_;
  bool configured_ = false;
};

}  // namespace scara

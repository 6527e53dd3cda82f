#pragma once
// The dynamic-surface part shared by DSC and FADSC (eqs. 17–20):
//
//   S1 = x1 − x1d                                  (17)
//   x̄2 = −c1 S1 + ẋ1d,   u α̇1 + α1 = x̄2,  α1(0) = x̄2(0)      (19)
//   S2 = x2 − α1                                   (18)
//   ξ  = α1 − x̄2,  so α̇1 = −ξ / u                 (20)
//
// The filter runs in discrete time at the control period T: between samples x̄2 is held, so
// the exact update is α1 ← x̄2 + (α1 − x̄2) e^{−T/u}.

#include <cmath>
#include <optional>
#include <string>

#include "scara/common/types.hpp"

namespace scara {

// The rules both controllers' surface gains obey: c1 > 0, c2 > 0 and 0 < u < 2/3, the paper's
// condition after eq. 28. Returns the first rule broken.
inline std::optional<std::string> validate_surface_gains(double c1, double c2, double u) {
  if (!std::isfinite(c1) || c1 <= 0.0) return "c1 must be > 0";
  if (!std::isfinite(c2) || c2 <= 0.0) return "c2 must be > 0";
  if (!std::isfinite(u) || u <= 0.0 || u >= 2.0 / 3.0) {
    return "u must satisfy 0 < u < 2/3 (the stability condition after eq. 28)";
  }
  return std::nullopt;
}

struct SurfaceSignals {
  JointVector first_surface;       // S1
  JointVector second_surface;      // S2
  JointVector filter_error;        // ξ
  JointVector virtual_velocity;    // α1
  JointVector virtual_accel;       // α̇1
};

class SurfaceFilter {
 public:
  void configure(double first_surface_gain, double filter_time_constant, double period_s) {
    first_surface_gain_ = first_surface_gain;
    filter_time_constant_ = filter_time_constant;
    decay_ = std::exp(-period_s / filter_time_constant);
  }
  void reset() noexcept { initialised_ = false; }

  // Signals at this sample; then advances α1 to the next sample.
  SurfaceSignals evaluate_and_advance(const JointState& state, const JointReference& reference) noexcept {
    SurfaceSignals s;
    s.first_surface = state.position - reference.position;
    const JointVector stabilising_velocity = -first_surface_gain_ * s.first_surface + reference.velocity;
    if (!initialised_) {
      filtered_velocity_ = stabilising_velocity;  // α1(0) = x̄2(0)
      initialised_ = true;
    }
    s.virtual_velocity = filtered_velocity_;
    s.second_surface = state.velocity - filtered_velocity_;
    s.filter_error = filtered_velocity_ - stabilising_velocity;
    s.virtual_accel = -s.filter_error / filter_time_constant_;
    filtered_velocity_ = stabilising_velocity + (filtered_velocity_ - stabilising_velocity) * decay_;
    return s;
  }

 private:
  double first_surface_gain_ = 1.0;
  double filter_time_constant_ = 0.01;
  double decay_ = 0.0;
  bool initialised_ = false;
  JointVector filtered_velocity_ = JointVector::Zero();
};

}  // namespace scara

#pragma once
/// The tracking state of a law whose own state cannot reproduce an arbitrary applied torque (DSC,
/// CTC; docs/controllers.md "Tracking mode"): a bias b added to the law's output,
///
///   τ_k = τ_law,k + b_k
///   tracking (the plant applied τ_a,k ≠ τ_k):   b_{k+1} = b_k + (τ_a,k − τ_k)     (conditioning)
///   applied  (τ_k was what the plant held):     b_{k+1} = e^{−T/T_b} b_k           (release)
///
/// While the law is not applied its answer therefore equals the applied torque one period late plus
/// its own change over the period; once applied, the difference to its own law fades with the time
/// constant T_b, so the largest step it adds is |b| T/T_b instead of |b| at once. A law that is never
/// conditioned has b = 0 and its output is left untouched (not even + 0.0), bit for bit.
/// Allocation-free.

#include <cmath>
#include <optional>
#include <string>

#include "scara/common/types.hpp"

namespace scara {

/// T_b > 0 and finite, or the rule broken.
inline std::optional<std::string> validate_tracking_time_constant(double time_constant_s) {
  if (!std::isfinite(time_constant_s) || time_constant_s <= 0.0) return "tracking_time_constant must be finite and > 0 [s]";
  return std::nullopt;
}

class TrackingBias {
 public:
  void configure(double period_s, double time_constant_s) noexcept { release_ = std::exp(-period_s / time_constant_s); }
  void reset() noexcept {
    active_ = false;
    decay_pending_ = false;
    bias_.setZero();
  }

  /// The law's raw output of this period in, its answer out; remembers it for condition().
  JointVector output(const JointVector& law_torque) noexcept {
    if (active_ && decay_pending_) {
      bias_ *= release_;
      if (bias_.cwiseAbs().maxCoeff() < 1e-12) reset();  // faded out: back to the bare law
    }
    answer_ = active_ ? JointVector(law_torque + bias_) : law_torque;
    decay_pending_ = true;
    return answer_;
  }
  /// The plant held `applied` over the period of the last output().
  void condition(const JointVector& applied) noexcept {
    bias_ += applied - answer_;
    active_ = true;
    decay_pending_ = false;
  }

 private:
  double release_ = 0.0;
  bool active_ = false;
  bool decay_pending_ = false;
  JointVector bias_ = JointVector::Zero();
  JointVector answer_ = JointVector::Zero();
};

}  // namespace scara

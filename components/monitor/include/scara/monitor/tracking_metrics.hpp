#pragma once
// Tracking metrics of the paper's Tables 2 and 3, per joint, over the sampled error e = q − q_d:
//   MAPE = max_k |e_k|                 (maximum absolute peaking error)
//   IAE  = ∫|e| dt ≈ Σ_k |e_k| T      (rectangle rule over the control samples)
//   IAE/T_run = IAE / (N T)            the time average, which is what the paper's IAE column
//                                      appears to be (docs/metrics.md)

#include <cstdint>

#include "scara/common/types.hpp"

namespace scara {

class TrackingMetrics {
 public:
  void reset() noexcept { *this = TrackingMetrics{}; }

  void add(const JointVector& error, double period_s) noexcept {
    const JointVector magnitude = error.cwiseAbs();
    max_absolute_error_ = max_absolute_error_.cwiseMax(magnitude);
    integral_absolute_error_ += magnitude * period_s;
    duration_s_ += period_s;
    ++samples_;
  }

  const JointVector& mape() const noexcept { return max_absolute_error_; }
  const JointVector& iae() const noexcept { return integral_absolute_error_; }
  JointVector iae_mean() const noexcept {
    return duration_s_ > 0.0 ? JointVector(integral_absolute_error_ / duration_s_) : JointVector::Zero();
  }
  double duration_s() const noexcept { return duration_s_; }
  std::int64_t samples() const noexcept { return samples_; }

 private:
  JointVector max_absolute_error_ = JointVector::Zero();
  JointVector integral_absolute_error_ = JointVector::Zero();
  double duration_s_ = 0.0;
  std::int64_t samples_ = 0;
};

/// What the tracking costs the drives, per joint, over the applied torque sequence τ_k (the trace's
/// tau columns; the paper scores tracking only):
///   RMS torque        sqrt( Σ_k τ_k² / N )
///   total variation   Σ_{k≥1} |τ_k − τ_{k−1}| / (N T)   per second: how much the command chatters
/// Fed in period order by both loops (in-process and the monitor) with the same torques, so a
/// lockstep run reports the same figures to the last bit.
class ControlEffort {
 public:
  void add(const JointVector& torque, double period_s) noexcept {
    if (samples_ > 0) total_variation_ += (torque - previous_).cwiseAbs();
    sum_of_squares_ += torque.cwiseAbs2();
    previous_ = torque;
    duration_s_ += period_s;
    ++samples_;
  }

  JointVector rms() const noexcept {
    return samples_ > 0 ? JointVector((sum_of_squares_ / static_cast<double>(samples_)).cwiseSqrt())
                        : JointVector::Zero();
  }
  JointVector total_variation_per_s() const noexcept {
    return duration_s_ > 0.0 ? JointVector(total_variation_ / duration_s_) : JointVector::Zero();
  }
  std::int64_t samples() const noexcept { return samples_; }

 private:
  JointVector sum_of_squares_ = JointVector::Zero();
  JointVector total_variation_ = JointVector::Zero();
  JointVector previous_ = JointVector::Zero();
  double duration_s_ = 0.0;
  std::int64_t samples_ = 0;
};

}  // namespace scara

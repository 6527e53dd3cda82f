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

}  // namespace scara

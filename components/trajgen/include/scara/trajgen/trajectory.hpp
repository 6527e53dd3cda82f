#pragma once
// Desired joint trajectories of the paper's simulation section, with analytic derivatives.
//
// Trajectory 1 (mixed sine), the same on every joint:
//   q_d(t) = Σ_i A_i sin(ω_i t), paper: A = (0.2, 0.2, 0.2), ω = (5, 3, 1) rad/s.
// Trajectory 2 (triangle), read from the printed piecewise formula
//   q_d = k (t − 2.5 m) on the rising segments and −k (t − 2.5 n) on the falling ones:
//   the wave crosses zero every half period P/2 = 2.5 s, rising through zero at t = 0, P, 2P, …
//   and falling through zero at P/2, 3P/2, …, so its peaks are ±k P/4 at t = P/4 + j P/2.
//   Slope k = 0.4 on joints 1, 2, 4 and 0.16 on joint 3 (peaks 0.5 rad and 0.2 m).
//   q̇_d = ±k; q̈_d = 0 between corners (the corners are velocity jumps, impulses in q̈_d that
//   no sampled signal can carry). docs/trajectories.md explains this reading.

#include <array>
#include <optional>
#include <string>
#include <vector>

#include "scara/common/types.hpp"

namespace scara {

struct SineComponent {
  double amplitude = 0.0;          // rad (m on joint 3)
  double angular_frequency = 0.0;  // rad/s
};

struct MixedSineParameters {
  std::vector<SineComponent> components{{0.2, 5.0}, {0.2, 3.0}, {0.2, 1.0}};
};

struct TriangleParameters {
  JointVector slope = (JointVector() << 0.4, 0.4, 0.16, 0.4).finished();  // k per joint
  double period_s = 5.0;                                                   // P
};

enum class TrajectoryKind { kMixedSine = 1, kTriangle = 2 };

struct TrajectoryParameters {
  MixedSineParameters mixed_sine;
  TriangleParameters triangle;
};

std::optional<std::string> validate(const TrajectoryParameters& parameters);

// x_1d(t), ẋ_1d(t), ẍ_1d(t) of the chosen trajectory. Allocation-free.
JointReference mixed_sine_reference(const MixedSineParameters& parameters, double time_s);
JointReference triangle_reference(const TriangleParameters& parameters, double time_s);

class TrajectoryGenerator {
 public:
  TrajectoryGenerator(TrajectoryKind kind, TrajectoryParameters parameters);
  JointReference sample(double time_s) const;
  TrajectoryKind kind() const noexcept { return kind_; }

 private:
  TrajectoryKind kind_;
  TrajectoryParameters parameters_;
};

}  // namespace scara

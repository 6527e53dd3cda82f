#pragma once
// Shared helpers for the model tests: reproducible random joint states and angle comparison.

#include <cmath>
#include <cstdint>
#include <numbers>
#include <random>
#include <sstream>
#include <string>

#include "scara/model/scara_model.hpp"

namespace scara::test {

inline constexpr double kPi = std::numbers::pi;
inline constexpr double kTwoPi = 2.0 * std::numbers::pi;

// a − b reduced to [−π, π]: the distance between two angles modulo 2π.
inline double angle_difference(double a, double b) { return std::remainder(a - b, kTwoPi); }

// A double in %g style (std::to_string's fixed six decimals would print small values as 0).
inline std::string format_number(double value) {
  std::ostringstream text;
  text << value;
  return text.str();
}

// The paper's arm (m = 10, 5, 3, 3 kg; l1 = 0.2 m, l2 = 0.25 m; R = 0.03 m; g = 9.81).
inline ScaraParameters paper_parameters() { return ScaraParameters{}; }

// Fixed-seed generator so that a failure reproduces.
class StateSampler {
 public:
  explicit StateSampler(std::uint64_t seed) : engine_(seed) {}

  double uniform(double low, double high) {
    return std::uniform_real_distribution<double>(low, high)(engine_);
  }

  // Joint positions spanning more than one turn on the revolute joints, stroke in [0, 0.3] m.
  JointVector position() {
    JointVector q;
    q << uniform(-kTwoPi, kTwoPi), uniform(-kTwoPi, kTwoPi), uniform(0.0, 0.3),
        uniform(-kTwoPi, kTwoPi);
    return q;
  }

  // Joint velocities of a fast move: up to 3 rad/s and 0.5 m/s.
  JointVector velocity() {
    JointVector qd;
    qd << uniform(-3.0, 3.0), uniform(-3.0, 3.0), uniform(-0.5, 0.5), uniform(-3.0, 3.0);
    return qd;
  }

  // Joint accelerations up to 10 rad/s² and 2 m/s².
  JointVector acceleration() {
    JointVector qdd;
    qdd << uniform(-10.0, 10.0), uniform(-10.0, 10.0), uniform(-2.0, 2.0), uniform(-10.0, 10.0);
    return qdd;
  }

  // Rotor inertias reflected to the joints, of the order of the link inertias.
  JointVector drive_inertia() {
    JointVector j;
    j << uniform(0.001, 0.05), uniform(0.001, 0.05), uniform(0.1, 1.0), uniform(0.0005, 0.01);
    return j;
  }

 private:
  std::mt19937_64 engine_;
};

}  // namespace scara::test

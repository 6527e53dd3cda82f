#include "scara/trajgen/trajectory.hpp"

#include <cmath>
#include <stdexcept>

namespace scara {

std::optional<std::string> validate(const TrajectoryParameters& p) {
  for (const auto& component : p.mixed_sine.components) {
    if (!std::isfinite(component.amplitude) || !std::isfinite(component.angular_frequency)) {
      return "mixed sine amplitudes and frequencies must be finite";
    }
  }
  if (!p.triangle.slope.allFinite()) return "triangle slopes must be finite";
  if (!std::isfinite(p.triangle.period_s) || p.triangle.period_s <= 0.0) {
    return "triangle period must be finite and > 0";
  }
  return std::nullopt;
}

JointReference mixed_sine_reference(const MixedSineParameters& p, double t) {
  double position = 0.0;
  double velocity = 0.0;
  double acceleration = 0.0;
  for (const auto& c : p.components) {
    const double w = c.angular_frequency;
    position += c.amplitude * std::sin(w * t);
    velocity += c.amplitude * w * std::cos(w * t);
    acceleration -= c.amplitude * w * w * std::sin(w * t);
  }
  JointReference reference;
  reference.time_s = t;
  reference.position.setConstant(position);
  reference.velocity.setConstant(velocity);
  reference.acceleration.setConstant(acceleration);
  return reference;
}

JointReference triangle_reference(const TriangleParameters& p, double t) {
  const double period = p.period_s;
  const double quarter = 0.25 * period;
  // Phase measured from the rising zero crossing nearest below t + P/4, in [0, P).
  const double phase = std::fmod(std::fmod(t + quarter, period) + period, period);
  // Rising on phase ∈ [0, P/2): unit wave w = phase − P/4; falling after: w = 3P/4 − phase.
  const bool rising = phase < 0.5 * period;
  const double unit_position = rising ? phase - quarter : 3.0 * quarter - phase;
  const double unit_velocity = rising ? 1.0 : -1.0;
  JointReference reference;
  reference.time_s = t;
  reference.position = p.slope * unit_position;
  reference.velocity = p.slope * unit_velocity;
  reference.acceleration.setZero();
  return reference;
}

TrajectoryGenerator::TrajectoryGenerator(TrajectoryKind kind, TrajectoryParameters parameters)
    : kind_(kind), parameters_(std::move(parameters)) {
  if (auto error = validate(parameters_)) throw std::invalid_argument("trajectory: " + *error);
}

JointReference TrajectoryGenerator::sample(double time_s) const {
  return kind_ == TrajectoryKind::kMixedSine ? mixed_sine_reference(parameters_.mixed_sine, time_s)
                                             : triangle_reference(parameters_.triangle, time_s);
}

}  // namespace scara

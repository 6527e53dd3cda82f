#include "scara/controller/ctc_controller.hpp"

#include <cmath>
#include <stdexcept>

namespace scara {

std::optional<std::string> validate(const CtcParameters& p, double control_period_s) {
  for (int j = 0; j < kJointCount; ++j) {
    const std::string joint = "[" + std::to_string(j) + "]";
    if (!std::isfinite(p.proportional_gain(j)) || p.proportional_gain(j) <= 0.0) {
      return "kp" + joint + " must be finite and > 0";
    }
    if (!std::isfinite(p.derivative_gain(j)) || p.derivative_gain(j) <= 0.0) {
      return "kd" + joint + " must be finite and > 0";
    }
    if (control_period_s > 0.0 && p.derivative_gain(j) * control_period_s >= 2.0) {
      return "kd" + joint + " must satisfy kd T < 2 with T = control_period_s (the sampled error loop diverges)";
    }
  }
  if (auto error = validate_tracking_time_constant(p.tracking_time_constant)) return error;
  if (auto error = validate(p.nominal_model)) return "nominal model: " + *error;
  return std::nullopt;
}

CtcController::CtcController(CtcParameters parameters) : parameters_(std::move(parameters)) {
  if (auto error = validate(parameters_, 0.0)) throw std::invalid_argument("ctc: " + *error);
}

void CtcController::configure(double control_period_s) {
  if (!std::isfinite(control_period_s) || control_period_s <= 0.0) {
    throw std::invalid_argument("ctc: the control period must be finite and > 0");
  }
  if (auto error = validate(parameters_, control_period_s)) throw std::invalid_argument("ctc: " + *error);
  bias_.configure(control_period_s, parameters_.tracking_time_constant);
  bias_.reset();
  configured_ = true;
}

JointVector CtcController::update(double /*time_s*/, const JointState& state,
                                  const JointReference& reference) noexcept {
  if (!configured_) return JointVector::Zero();
  const ScaraParameters& model = parameters_.nominal_model;
  const JointVector error = reference.position - state.position;
  const JointVector error_rate = reference.velocity - state.velocity;
  const JointVector v = reference.acceleration + parameters_.derivative_gain.cwiseProduct(error_rate) +
                        parameters_.proportional_gain.cwiseProduct(error);
  return bias_.output(mass_matrix(model, state.position) * v +
                      coriolis_matrix(model, state.position, state.velocity) * state.velocity + gravity_vector(model));
}

}  // namespace scara

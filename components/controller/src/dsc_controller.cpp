#include "scara/controller/dsc_controller.hpp"

#include <cmath>
#include <stdexcept>

namespace scara {

std::optional<std::string> validate(const DscParameters& p) {
  if (auto error = validate_surface_gains(p.first_surface_gain, p.second_surface_gain, p.filter_time_constant)) {
    return error;
  }
  if (auto error = validate_tracking_time_constant(p.tracking_time_constant)) return error;
  if (auto error = validate(p.nominal_model)) return "nominal model: " + *error;
  return std::nullopt;
}

DscController::DscController(DscParameters parameters) : parameters_(std::move(parameters)) {
  if (auto error = validate(parameters_)) throw std::invalid_argument("dsc: " + *error);
}

void DscController::configure(double control_period_s) {
  if (!std::isfinite(control_period_s) || control_period_s <= 0.0) {
    throw std::invalid_argument("dsc: the control period must be finite and > 0");
  }
  filter_.configure(parameters_.first_surface_gain, parameters_.filter_time_constant, control_period_s);
  filter_.reset();
  bias_.configure(control_period_s, parameters_.tracking_time_constant);
  bias_.reset();
  configured_ = true;
}

void DscController::reset() noexcept {
  filter_.reset();
  bias_.reset();
}

JointVector DscController::update(double /*time_s*/, const JointState& state,
                                  const JointReference& reference) noexcept {
  if (!configured_) return JointVector::Zero();
  const SurfaceSignals s = filter_.evaluate_and_advance(state, reference);
  const ScaraParameters& model = parameters_.nominal_model;
  // Eq. 23 (plus the tracking bias, zero unless the law was conditioned).
  return bias_.output(-parameters_.second_surface_gain * s.second_surface - s.first_surface - s.filter_error +
         gravity_vector(model) +
         coriolis_matrix(model, state.position, state.velocity) * s.virtual_velocity +
         mass_matrix(model, state.position) * s.virtual_accel);
}

}  // namespace scara

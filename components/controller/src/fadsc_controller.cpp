#include "scara/controller/fadsc_controller.hpp"

#include <cmath>
#include <stdexcept>

#include "scara/controller/tracking_bias.hpp"

namespace scara {
namespace {

struct SignalName {
  const char* prefix;
  FuzzyInput::Signal signal;
};
// Longest prefixes first, so "dqd" is not read as "dq" + "d".
constexpr SignalName kSignalNames[] = {
    {"dqd", FuzzyInput::Signal::kDesiredVelocity},
    {"dq", FuzzyInput::Signal::kVelocity},
    {"qd", FuzzyInput::Signal::kDesiredPosition},
    {"q", FuzzyInput::Signal::kPosition},
    {"e", FuzzyInput::Signal::kPositionError},
};

double signal_value(const FuzzyInput& input, const JointState& state, const JointReference& reference) {
  const int j = input.joint;
  switch (input.signal) {
    case FuzzyInput::Signal::kPosition: return state.position(j);
    case FuzzyInput::Signal::kVelocity: return state.velocity(j);
    case FuzzyInput::Signal::kDesiredPosition: return reference.position(j);
    case FuzzyInput::Signal::kDesiredVelocity: return reference.velocity(j);
    case FuzzyInput::Signal::kPositionError: return state.position(j) - reference.position(j);
  }
  return 0.0;
}

}  // namespace

std::optional<FuzzyInput> parse_fuzzy_input(const std::string& name) {
  for (const auto& entry : kSignalNames) {
    const std::string prefix = entry.prefix;
    if (name.size() == prefix.size() + 1 && name.compare(0, prefix.size(), prefix) == 0) {
      const char digit = name.back();
      if (digit >= '1' && digit <= '4') return FuzzyInput{entry.signal, digit - '1'};
      return std::nullopt;
    }
  }
  return std::nullopt;
}

std::string fuzzy_input_name(const FuzzyInput& input) {
  for (const auto& entry : kSignalNames) {
    if (entry.signal == input.signal) return entry.prefix + std::to_string(input.joint + 1);
  }
  return "?";
}

std::optional<std::string> validate(const FadscParameters& p) {
  if (auto error = validate_surface_gains(p.first_surface_gain, p.second_surface_gain, p.filter_time_constant)) {
    return error;
  }
  if (!std::isfinite(p.adaptation_gain) || p.adaptation_gain <= 0.0) return "m must be > 0";
  if (!std::isfinite(p.leakage) || p.leakage < 0.0) return "the leakage k must be >= 0";
  if (auto error = validate_tracking_time_constant(p.tracking_time_constant)) return error;
  if (p.inputs.empty() || p.inputs.size() > 12) return "the fuzzy system needs 1 to 12 inputs";
  for (const auto& input : p.inputs) {
    if (input.joint < 0 || input.joint >= kJointCount) return "fuzzy input joint out of range";
  }
  if (auto error = validate(p.sets)) return *error;
  return std::nullopt;
}

namespace {
FadscParameters validated(FadscParameters parameters) {
  if (auto error = validate(parameters)) throw std::invalid_argument("fadsc: " + *error);
  return parameters;
}
}  // namespace

FadscController::FadscController(FadscParameters parameters)
    : parameters_(validated(std::move(parameters))),
      basis_(parameters_.sets, static_cast<int>(parameters_.inputs.size())) {
  firing_.resize(basis_.rule_count());
  weights_.setZero(basis_.rule_count(), kJointCount);
  weights_before_.setZero(basis_.rule_count(), kJointCount);
  input_values_.resize(parameters_.inputs.size());
}

void FadscController::configure(double control_period_s) {
  if (!std::isfinite(control_period_s) || control_period_s <= 0.0) {
    throw std::invalid_argument("fadsc: the control period must be finite and > 0");
  }
  const double leakage_step = 2.0 * parameters_.leakage * control_period_s;
  if (leakage_step >= 2.0) {
    throw std::invalid_argument("fadsc: 2 k T must be < 2 for the discretised eq. 36 to be stable");
  }
  period_s_ = control_period_s;
  release_decay_ = std::exp(-control_period_s / parameters_.tracking_time_constant);
  filter_.configure(parameters_.first_surface_gain, parameters_.filter_time_constant, control_period_s);
  reset();
}

void FadscController::reset() noexcept {
  filter_.reset();
  weights_.setZero();
  releasing_ = false;
  release_ = 1.0;
}

JointVector FadscController::update(double /*time_s*/, const JointState& state,
                                    const JointReference& reference) noexcept {
  if (period_s_ <= 0.0) return JointVector::Zero();
  const SurfaceSignals s = filter_.evaluate_and_advance(state, reference);
  for (std::size_t i = 0; i < input_values_.size(); ++i) {
    input_values_[i] = signal_value(parameters_.inputs[i], state, reference);
  }
  basis_.evaluate(input_values_.data(), firing_);
  JointVector fuzzy_output;  // φ, eq. 32
  for (int k = 0; k < kJointCount; ++k) fuzzy_output(k) = firing_.dot(weights_.col(k));
  // Eq. 33.
  const JointVector torque = -parameters_.second_surface_gain * s.second_surface - s.first_surface -
                             s.filter_error - fuzzy_output;
  // Eq. 36 over one period: ϕ_k += T (m γ S2_k − 2 k ϕ_k).
  weights_before_ = weights_;  // same size: a copy, no allocation
  last_torque_ = torque;
  const double decay = 1.0 - 2.0 * parameters_.leakage * period_s_;
  // After tracking mode the adaptation comes back gradually: m_eff = m (1 − e^{−n T/T_r}) n periods
  // after the last conditioning (exactly m for a law that was never conditioned).
  double gain = parameters_.adaptation_gain;
  if (releasing_) {
    release_ = 1.0 - (1.0 - release_) * release_decay_;
    gain *= release_;
    if (release_ > 1.0 - 1e-12) releasing_ = false;
  }
  for (int k = 0; k < kJointCount; ++k) {
    weights_.col(k) = decay * weights_.col(k) + (period_s_ * gain * s.second_surface(k)) * firing_;
  }
  return torque;
}

void FadscController::track(const JointVector& applied) noexcept {
  if (period_s_ <= 0.0) return;
  // firing_ still holds γ(x) of the last update().
  const double energy = firing_.squaredNorm();
  if (!(energy > 0.0)) return;
  const JointVector error = applied - last_torque_;
  weights_ = weights_before_;
  for (int k = 0; k < kJointCount; ++k) weights_.col(k) -= (error(k) / energy) * firing_;
  last_torque_ = applied;
  releasing_ = true;
  release_ = 0.0;
}

double FadscController::adaptive_weight_norm() const noexcept { return weights_.norm(); }

}  // namespace scara

#include "scara/loop/period_core.hpp"

#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>

namespace scara::loop {

std::int64_t period_count(double duration_s, double period_s) {
  return static_cast<std::int64_t>(std::llround(duration_s / period_s));
}

void apply_brakes(ScaraPlant& plant, CommandMode mode) noexcept {
  const bool closed = mode == CommandMode::kStopped || mode == CommandMode::kWaiting;
  if (closed && !plant.braked()) plant.engage_brakes();
  if (!closed && plant.braked()) plant.release_brakes();
}

namespace {

PeriodParameters checked(PeriodParameters parameters) {
  if (!(parameters.period_s > 0.0) || !std::isfinite(parameters.period_s)) {
    throw std::invalid_argument("control period: must be finite and > 0 s, got " + std::to_string(parameters.period_s));
  }
  return parameters;
}

}  // namespace

PeriodCore::PeriodCore(ScaraPlant& plant, PeriodParameters parameters)
    : plant_(plant),
      parameters_(checked(std::move(parameters))),
      arbiter_(parameters_.arbiter),
      command_loss_(parameters_.command_loss) {
  for (const ScheduledPromotion& p : parameters_.promotions) {
    if (!arbiter_.accepts(p.controller_id)) {
      throw std::invalid_argument("scheduled promotion at period " + std::to_string(p.period) + ": controller id " +
                                  std::to_string(p.controller_id) + " is not an accepted controller id");
    }
  }
}

void PeriodCore::reset(const JointState& initial) {
  arbiter_.reset();
  command_loss_.reset();
  plant_.reset(initial);
  last_applied_.setZero();
  outcome_ = PeriodOutcome{};
}

bool PeriodCore::open(std::int64_t period, std::int64_t state_send_ns) noexcept {
  for (const ScheduledPromotion& p : parameters_.promotions) {
    if (p.period == period) arbiter_.request_promotion(p.controller_id);
  }
  outcome_.period = period;
  outcome_.time_s = static_cast<double>(period) * parameters_.period_s;
  const bool promoted = arbiter_.open_period(period, state_send_ns);
  outcome_.opened_with = arbiter_.active();
  return promoted;
}

const PeriodOutcome& PeriodCore::close() noexcept {
  PeriodOutcome& o = outcome_;
  o.state = plant_.state();
  o.decision = arbiter_.close_period();
  o.applied = command_loss_.on_period(o.period, o.decision.controller_id >= 0 ? &o.decision.torque : nullptr);
  arbiter_.applied(o.applied.torque);
  last_applied_ = o.applied.torque;
  o.active_after = arbiter_.active();
  apply_brakes(plant_, o.applied.mode);
  plant_.step(o.applied.torque, parameters_.period_s);
  o.diverged = plant_.diverged();
  return o;
}

DecisionRecord PeriodCore::finish() {
  arbiter_.finish();
  return record_of(arbiter_, command_loss_);
}

}  // namespace scara::loop

#include "scara/controller/controller_runner.hpp"

#include <limits>
#include <stdexcept>
#include <string>
#include <utility>

#include "scara/loop/swap_schedule.hpp"

namespace scara {

ControllerRunnerOptions ControllerProcessOptions::runner(double period_s, bool every_state_arrives) const {
  return {controller_id, faults, loop::join_period(join_at_s, period_s), status_every, every_state_arrives};
}

ControllerRunner::ControllerRunner(TrackingController& law, ControllerRunnerOptions options, double period_s,
                                   Clock clock)
    : law_(law), options_(std::move(options)), period_s_(period_s), clock_(clock) {
  if (!(period_s_ > 0.0)) throw std::invalid_argument("control period: must be > 0 s, got " + std::to_string(period_s_));
  if (clock_ == nullptr) throw std::invalid_argument("controller runner: no clock");
  law_.reset();
  // States before J count as answered, so the first update() is at J, as in the in-process loop.
  if (options_.join_period > 0) pairing_.answered(options_.join_period - 1);
}

double ControllerRunner::last_answered_time_s() const noexcept {
  return pairing_.last_answered() < 0 ? 0.0 : static_cast<double>(pairing_.last_answered()) * period_s_;
}

ControllerRunner::Output ControllerRunner::on_state(const StateSample& state) noexcept {
  Output out;
  if (options_.faults.state_lost(options_.controller_id, state.period)) return out;  // injected: lost on the link
  if (lost_.count > 0) return out;  // lockstep lost a state: this run answers nothing more
  if (state.period == newest_received_) {  // the lockstep plant's re-send of a state already here
    ++duplicate_states_;
    return out;
  }
  if (options_.every_state_arrives && newest_received_ >= 0 && state.period > newest_received_ + 1) {
    lost_ = {newest_received_ + 1, state.period - newest_received_ - 1};
    out.lost = lost_;
    return out;
  }
  if (state.period > newest_received_) newest_received_ = state.period;
  if (holding_ && state.period > held_.period) {
    released_ = held_;  // a newer state shows the held answer's period closed: it goes out now, late
    holding_ = false;
    out.release = &released_;
  }
  if (options_.faults.state_dropped(state.period)) return out;  // injected: this state never arrived
  if (const JointReference* reference = pairing_.on_state(state.period, state)) {
    const Output answered = answer(state, *reference);
    out.answer = answered.answer;
    out.status_due = answered.status_due;
  }
  return out;
}

ControllerRunner::Output ControllerRunner::on_reference(std::int64_t period, const JointReference& reference) noexcept {
  if (lost_.count > 0) return {};
  if (options_.faults.reference_dropped(period)) return {};  // injected: this reference never arrived
  // The parked state stays where it is while it is answered (answered() only clears the flag).
  if (const StateSample* parked = pairing_.on_reference(period, reference)) return answer(*parked, pairing_.reference(period));
  return {};
}

ControllerRunner::Output ControllerRunner::answer(const StateSample& state, const JointReference& reference) noexcept {
  const std::int64_t k = state.period;
  pairing_.answered(k);
  const std::int32_t id = options_.controller_id;
  if (options_.faults.silent(id, k)) return {};  // injected: stalled, the law does not run
  const std::int64_t start_ns = clock_();
  tracking_.applied(law_, k - 1, state.applied_torque);  // tracking mode, if our answer was not applied
  JointVector torque = law_.update(static_cast<double>(k) * period_s_, state.state, reference);  // t_k = k T
  const std::int64_t end_ns = clock_();
  tracking_.answered(k, torque);
  if (options_.faults.non_finite(id, k)) torque.setConstant(std::numeric_limits<double>::quiet_NaN());
  answer_ = ControllerAnswer{k, state.state.time_s, state.send_time_ns, torque, law_.adaptive_weight_norm(), end_ns,
                             end_ns - start_ns};
  ++answers_;
  Output out;
  out.status_due = options_.status_every > 0 && answers_ % static_cast<std::uint64_t>(options_.status_every) == 0;
  if (options_.faults.late(id, k)) {
    held_ = answer_;  // released by the next newer state (on_state)
    holding_ = true;
  } else {
    out.answer = &answer_;
  }
  return out;
}

}  // namespace scara

#include "scara/loop/arbiter.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "scara/common/nearest_rank.hpp"

namespace scara::loop {

void validate(const ArbiterParameters& p) {
  if (p.controller_ids.empty()) throw std::invalid_argument("loop.accepted_controller_ids: must not be empty");
  if (p.controller_ids.size() > static_cast<std::size_t>(kMaxControllers)) {
    throw std::invalid_argument("loop.accepted_controller_ids: at most " + std::to_string(kMaxControllers) + " ids");
  }
  for (std::size_t i = 0; i < p.controller_ids.size(); ++i) {
    if (p.controller_ids[i] < 0) throw std::invalid_argument("loop.accepted_controller_ids: ids must be >= 0");
    for (std::size_t j = 0; j < i; ++j) {
      if (p.controller_ids[i] == p.controller_ids[j]) {
        throw std::invalid_argument("loop.accepted_controller_ids: id " + std::to_string(p.controller_ids[i]) +
                                    " appears twice");
      }
    }
  }
  if (p.initial_active >= 0 &&
      std::find(p.controller_ids.begin(), p.controller_ids.end(), p.initial_active) == p.controller_ids.end()) {
    throw std::invalid_argument("--active-controller: id " + std::to_string(p.initial_active) +
                                " is not an accepted controller id");
  }
  if (p.failover_after_periods < 1) throw std::invalid_argument("loop.failover_after_periods: must be >= 1");
  if (p.standby_eligible_after < 1) throw std::invalid_argument("loop.standby_eligible_after: must be >= 1");
  if (!(p.torque_bound > 0.0)) throw std::invalid_argument("loop.command_torque_bound: must be > 0");
  if (p.demoted_failover_factor < 1) throw std::invalid_argument("demoted_failover_factor: must be >= 1");
  if (p.swap_window_periods < 1) throw std::invalid_argument("swap_window_periods: must be >= 1");
  if (p.swap_blend_periods < 0 || p.swap_blend_periods > 100000) {
    throw std::invalid_argument("loop.swap.blend_periods: must be in 0..100000");
  }
  if (p.smoothness_before_periods < 1 || p.smoothness_before_periods > kTorqueHistory) {
    throw std::invalid_argument("smoothness_before_periods: must be in 1.." + std::to_string(kTorqueHistory));
  }
  if (p.smoothness_after_periods < 1) throw std::invalid_argument("smoothness_after_periods: must be >= 1");
}

Verdict screen(const ArbiterParameters& p, const Answer& answer) noexcept {
  if (std::find(p.controller_ids.begin(), p.controller_ids.end(), answer.controller_id) == p.controller_ids.end()) {
    return Verdict::kUnknownController;
  }
  for (int j = 0; j < kJointCount; ++j) {
    if (!std::isfinite(answer.torque(j))) return Verdict::kNonFinite;
  }
  for (int j = 0; j < kJointCount; ++j) {
    if (!(std::abs(answer.torque(j)) <= p.torque_bound)) return Verdict::kOutOfRange;
  }
  return Verdict::kAccepted;
}

Arbiter::Arbiter(ArbiterParameters parameters) : parameters_(std::move(parameters)) {
  validate(parameters_);
  if (parameters_.initial_active < 0) parameters_.initial_active = parameters_.controller_ids.front();
  reset();
}

void Arbiter::reset() noexcept {
  slots_ = {};
  open_send_ns_ = silence_send_ns_ = 0;
  event_count_ = 0;
  rejected_ = {};
  active_ = parameters_.initial_active;
  requested_ = -1;
  open_ = -1;
  closed_ = true;
  swapped_now_ = swap_pending_ = failover_now_ = false;
  last_applied_.setZero();
  blend_from_ = -1;
  change_count_ = 0;
  active_silent_ = 0;
  last_active_period_ = first_served_ = first_served_ns_ = -1;
  silent_misses_ = 0;
  misses_ = consecutive_ = max_consecutive_ = 0;
  last_miss_period_ = longest_gap_end_ = -1;
  served_by_standby_ = promotion_requests_ = 0;
  windows_ = {};
  active_of_period_.fill(-1);
  fallback_started_now_ = false;
  fallback_window_ = -1;
  slewing_ = false;
  slew_limit_.setZero();
  slew_limited_periods_ = 0;
}

int Arbiter::index_of(std::int32_t controller_id) const noexcept {
  for (std::size_t i = 0; i < parameters_.controller_ids.size(); ++i) {
    if (parameters_.controller_ids[i] == controller_id) return static_cast<int>(i);
  }
  return -1;
}

bool Arbiter::answered(std::int32_t controller_id) const noexcept {
  const int i = index_of(controller_id);
  return i >= 0 && open_ >= 0 && slots_[static_cast<std::size_t>(i)].answered_period == open_;
}

bool Arbiter::eligible_index(int index) const noexcept {
  const Slot& slot = slots_[static_cast<std::size_t>(index)];
  return slot.answers >= std::max(slot.eligible_at, parameters_.standby_eligible_after);
}

bool Arbiter::eligible(std::int32_t controller_id) const noexcept {
  const int i = index_of(controller_id);
  return i >= 0 && eligible_index(i);
}

bool Arbiter::registered(std::int32_t controller_id) const noexcept {
  const int i = index_of(controller_id);
  return i >= 0 && slots_[static_cast<std::size_t>(i)].registered;
}

bool Arbiter::demoted(std::int32_t controller_id) const noexcept {
  const int i = index_of(controller_id);
  return i >= 0 && slots_[static_cast<std::size_t>(i)].demoted;
}

std::uint64_t Arbiter::answers(std::int32_t controller_id) const noexcept {
  const int i = index_of(controller_id);
  return i < 0 ? 0 : slots_[static_cast<std::size_t>(i)].answers;
}

int Arbiter::record(const ArbitrationEvent& event) noexcept {
  if (event_count_ >= kMaxEvents) return -1;
  events_[static_cast<std::size_t>(event_count_)] = event;
  return event_count_++;
}

void Arbiter::record_swap() noexcept {
  attach_window(swap_event_.period, record(swap_event_));
  swap_pending_ = false;
}

void Arbiter::request_promotion(std::int32_t controller_id) noexcept {
  ++promotion_requests_;
  if (index_of(controller_id) >= 0) requested_ = controller_id;
}

bool Arbiter::open_period(std::int64_t period, std::int64_t state_send_ns) noexcept {
  open_ = period;
  closed_ = false;
  swapped_now_ = false;
  failover_now_ = false;
  open_send_ns_ = state_send_ns;
  const int requested = index_of(requested_);
  if (requested >= 0 && requested_ != active_ && period > 0 &&
      slots_[static_cast<std::size_t>(requested)].answered_period == period - 1) {
    if (swap_pending_) record_swap();
    if (fallback_window_ >= 0) drop_window(fallback_window_);  // the silence ends in a swap, not a failover
    fallback_window_ = -1;
    slewing_ = false;
    swap_event_ = ArbitrationEvent{};
    swap_event_.kind = EventKind::kSwap;
    swap_event_.period = period;
    swap_event_.from = active_;
    swap_event_.to = requested_;
    swap_event_.last_from_period = last_active_period_;
    swap_event_.blend_periods = parameters_.swap_blend_periods;
    blend_from_ = parameters_.swap_blend_periods > 0 ? index_of(active_) : -1;
    swap_pending_ = true;
    swapped_now_ = true;
    slots_[static_cast<std::size_t>(requested)].demoted = false;  // asked for: trusted again
    active_ = requested_;
    active_silent_ = 0;
    first_served_ = -1;
    silent_misses_ = 0;
  }
  if (requested_ >= 0 && requested_ == active_) requested_ = -1;
  active_of_period_[static_cast<std::size_t>(period % kActiveHistory)] = active_;
  return swapped_now_;
}

Verdict Arbiter::offer(const Answer& answer) noexcept {
  const Verdict screened = screen(parameters_, answer);
  switch (screened) {
    case Verdict::kUnknownController: ++rejected_.unknown_controller; return screened;
    case Verdict::kNonFinite: ++rejected_.non_finite; return screened;
    case Verdict::kOutOfRange: ++rejected_.out_of_range; return screened;
    default: break;
  }
  Slot& slot = slots_[static_cast<std::size_t>(index_of(answer.controller_id))];
  const bool is_active = answer.controller_id == active_;
  const auto seq = static_cast<std::int64_t>(answer.state_seq);
  if (open_ < 0 || seq != open_ || slot.answered_period == open_) {
    // The first answer to a period already closed from the controller that was active in that
    // period is late; anything else is stale (old, duplicate, or for a period not yet opened).
    // "Active in that period", not "active now": whether such an answer arrives before or after a
    // failover at the next close must not change how it is counted (lockstep equals in-process).
    if (seq < open_ && slot.answered_period < seq && was_active(answer.controller_id, seq)) {
      ++rejected_.late;
      return Verdict::kLate;
    }
    ++rejected_.stale;
    return Verdict::kStale;
  }
  // An answer to the open period. Once the period is closed it is not applied, but it still proves
  // its controller alive (it counts towards eligibility and a pending promotion); the active's
  // is counted late.
  slot.registered = true;
  slot.answered_period = open_;
  slot.torque = answer.torque;
  slot.received_ns = answer.received_ns;
  slot.adaptive_weight_norm = answer.adaptive_weight_norm;
  ++slot.answers;
  if (closed_ && is_active) {
    ++rejected_.late;
    return Verdict::kLate;
  }
  return Verdict::kAccepted;
}

bool Arbiter::was_active(std::int32_t controller_id, std::int64_t period) const noexcept {
  if (period < 0 || open_ - period >= kActiveHistory) return controller_id == active_;  // too old to know: now
  return active_of_period_[static_cast<std::size_t>(period % kActiveHistory)] == controller_id;
}

int Arbiter::serving_index(int active_index) const noexcept {
  if (active_index >= 0 && slots_[static_cast<std::size_t>(active_index)].answered_period == open_) return active_index;
  const int count = static_cast<int>(parameters_.controller_ids.size());
  for (int pass = 0; pass < 2; ++pass) {
    for (int i = 0; i < count; ++i) {
      const Slot& slot = slots_[static_cast<std::size_t>(i)];
      if (slot.demoted != (pass == 1)) continue;  // demoted standbys serve last
      if (i != active_index && slot.answered_period == open_ && eligible_index(i)) return i;
    }
  }
  return -1;
}

void Arbiter::shape_torque(const JointVector& answer, PeriodDecision& decision) noexcept {
  decision.torque = answer;
  // Bumpless swap: blend from the old active's answer to k while the blend lasts, or from its
  // last answer when the one to k is missing (the slot keeps its newest accepted answer).
  if (blend_from_ >= 0 && !decision.from_standby && open_ < swap_event_.period + parameters_.swap_blend_periods) {
    const double w = static_cast<double>(open_ - swap_event_.period + 1) /
                     static_cast<double>(parameters_.swap_blend_periods + 1);
    decision.torque = w * answer + (1.0 - w) * slots_[static_cast<std::size_t>(blend_from_)].torque;
    decision.blend_weight = w;
    return;
  }
  if (!decision.from_standby && !slewing_) return;
  if (!slewing_) {  // a fallback begins: the loop's own level, once
    JointVector p99, max;
    recent_level(std::min<std::int64_t>(change_count_, parameters_.smoothness_before_periods), p99, max);
    slew_limit_ = (2.0 * p99).cwiseMax(max);
    slewing_ = true;
  }
  bool clipped = false;
  decision.torque = slew_limited(answer, clipped);
  decision.slew_limited = clipped;
  if (clipped) ++slew_limited_periods_;
  if (!clipped && !decision.from_standby) slewing_ = false;  // the active's answer passed: caught up
}

PeriodDecision Arbiter::close_period() noexcept {
  closed_ = true;
  PeriodDecision decision;
  decision.period = open_;
  const int active_index = index_of(active_);
  const int applied = serving_index(active_index);
  if (applied >= 0) {
    const Slot& slot = slots_[static_cast<std::size_t>(applied)];
    decision.controller_id = parameters_.controller_ids[static_cast<std::size_t>(applied)];
    decision.from_standby = applied != active_index;
    shape_torque(slot.torque, decision);
    decision.received_ns = slot.received_ns;
    decision.adaptive_weight_norm = slot.adaptive_weight_norm;
    consecutive_ = 0;
    if (decision.from_standby) ++served_by_standby_;
  } else {
    count_miss();
  }
  if (applied >= 0 && applied == active_index) {
    if (fallback_window_ >= 0) drop_window(fallback_window_);  // the active is back: no switch happened
    fallback_window_ = -1;
    active_silent_ = 0;
    last_active_period_ = open_;
    first_served_ = -1;
    silent_misses_ = 0;
    return decision;
  }
  if (++active_silent_ == 1) silence_send_ns_ = open_send_ns_;
  if (applied < 0) {
    ++silent_misses_;
    return decision;
  }
  if (first_served_ < 0) {
    first_served_ = open_;
    first_served_ns_ = decision.received_ns;
    fallback_started_now_ = true;  // applied() opens its bumpless window
  }
  const std::uint64_t needed = slots_[static_cast<std::size_t>(applied)].demoted
                                   ? parameters_.demoted_failover_factor * parameters_.failover_after_periods
                                   : parameters_.failover_after_periods;
  if (active_silent_ >= needed) fail_over(active_index, applied);
  return decision;
}

void Arbiter::count_miss() noexcept {
  ++misses_;
  last_miss_period_ = open_;
  if (++consecutive_ > max_consecutive_) {
    max_consecutive_ = consecutive_;
    longest_gap_end_ = open_;
  }
  if (swap_pending_ && open_ < swap_event_.period + parameters_.swap_window_periods) ++swap_event_.missed_periods;
}

// The serving standby (slot `applied`) becomes the active from the next period; the old active
// (slot `active_index`, if any) is demoted.
void Arbiter::fail_over(int active_index, int applied) noexcept {
  const std::int32_t to = parameters_.controller_ids[static_cast<std::size_t>(applied)];
  blend_from_ = -1;
  if (swap_pending_) record_swap();
  failover_event_ = ArbitrationEvent{};
  failover_event_.kind = EventKind::kFailover;
  failover_event_.period = open_ + 1;
  failover_event_.from = active_;
  failover_event_.to = to;
  failover_event_.last_from_period = last_active_period_;
  failover_event_.first_served_period = first_served_;
  failover_event_.missed_periods = silent_misses_;
  failover_event_.takeover_ns = first_served_ns_ - silence_send_ns_;
  failover_now_ = true;
  if (active_index >= 0) {
    Slot& demoted = slots_[static_cast<std::size_t>(active_index)];
    demoted.eligible_at = demoted.answers + parameters_.standby_eligible_after;
    demoted.demoted = true;
  }
  slots_[static_cast<std::size_t>(applied)].demoted = false;
  active_ = to;
  active_silent_ = 0;
  last_active_period_ = open_;
  first_served_ = -1;
  silent_misses_ = 0;
}

void Arbiter::measure_swap_start(const JointVector& step) noexcept {
  swap_event_.step = step;
  swap_event_.max_change_after = step;
  // p99 (nearest rank) of the |Δτ| of the periods before this one, joint by joint.
  const std::int64_t n = std::min<std::int64_t>(change_count_, parameters_.smoothness_before_periods);
  swap_event_.before_samples = n;
  JointVector max;
  recent_level(n, swap_event_.p99_change_before, max);
}

void Arbiter::applied(const JointVector& torque) noexcept {
  const JointVector change = (torque - last_applied_).cwiseAbs();
  const double step = change.maxCoeff();
  last_applied_ = torque;
  if (swapped_now_) {
    swap_event_.torque_step = step;
    measure_swap_start(change);  // before this period's change joins the history
  } else if (swap_pending_) {
    swap_event_.max_change_after = swap_event_.max_change_after.cwiseMax(change);
  }
  if (swapped_now_) open_window(open_);  // both before this period's change joins the history
  if (fallback_started_now_) {
    open_window(open_);
    fallback_window_ = open_;
    fallback_started_now_ = false;
  }
  changes_[static_cast<std::size_t>(change_count_ % kTorqueHistory)] = change;
  ++change_count_;
  advance_windows(open_, change);
  if (failover_now_) {
    failover_event_.torque_step = step;
    attach_window(failover_event_.first_served_period, record(failover_event_));
    fallback_window_ = -1;
    failover_now_ = false;
  }
  if (swap_pending_ && open_ + 1 >= swap_event_.period + std::max(parameters_.swap_window_periods,
                                                                   parameters_.smoothness_after_periods)) {
    record_swap();
  }
}

void Arbiter::recent_level(std::int64_t n, JointVector& p99, JointVector& max) noexcept {
  p99.setZero();
  max.setZero();
  if (n <= 0) return;
  const auto rank = static_cast<std::int64_t>(nearest_rank(0.99, static_cast<std::uint64_t>(n)));
  for (int j = 0; j < kJointCount; ++j) {
    for (std::int64_t i = 0; i < n; ++i) {
      const std::int64_t at = (change_count_ - 1 - i) % kTorqueHistory;
      scratch_[static_cast<std::size_t>(i)] = changes_[static_cast<std::size_t>(at)](j);
    }
    max(j) = *std::max_element(scratch_.begin(), scratch_.begin() + n);
    std::nth_element(scratch_.begin(), scratch_.begin() + (rank - 1), scratch_.begin() + n);
    p99(j) = scratch_[static_cast<std::size_t>(rank - 1)];
  }
}

JointVector Arbiter::slew_limited(const JointVector& torque, bool& clipped) noexcept {
  JointVector out = torque;
  for (int j = 0; j < kJointCount; ++j) {
    const double limit = slew_limit_(j);
    if (!(limit > 0.0)) continue;  // no history to judge by: not limited
    const double change = torque(j) - last_applied_(j);
    if (std::abs(change) > limit) {
      out(j) = last_applied_(j) + std::copysign(limit, change);
      clipped = true;
    }
  }
  return out;
}

void Arbiter::open_window(std::int64_t start) noexcept {
  for (Window& w : windows_) {
    if (w.open) continue;
    w = Window{};
    w.open = true;
    w.start = start;
    w.figures.switch_period = start;
    recent_level(std::min<std::int64_t>(change_count_, kSettledPeriods), w.figures.level_p99_before,
                 w.figures.level_max_before);
    w.figures.level_before_samples = std::min<std::int64_t>(change_count_, kSettledPeriods);
    return;
  }
}

void Arbiter::attach_window(std::int64_t start, int event) noexcept {
  if (event < 0) return;
  for (Window& w : windows_) {
    if (w.open && w.start == start && w.event < 0) {
      w.event = event;
      return;
    }
  }
}

void Arbiter::drop_window(std::int64_t start) noexcept {
  for (Window& w : windows_) {
    if (w.open && w.start == start && w.event < 0) w.open = false;
  }
}

void Arbiter::advance_windows(std::int64_t period, const JointVector& change) noexcept {
  for (int i = 0; i < kMaxOpenWindows; ++i) {
    Window& w = windows_[static_cast<std::size_t>(i)];
    if (!w.open) continue;
    const std::int64_t n = period - w.start;
    if (n < kAfterSwitchPeriods) {
      w.figures.max_change_after_switch = w.figures.max_change_after_switch.cwiseMax(change);
      w.figures.after_switch_samples = n + 1;
    }
    if (n == kSettledFrom + kSettledPeriods - 1) close_window(i, kSettledPeriods);
  }
}

void Arbiter::close_window(int i, std::int64_t settled_samples) noexcept {
  Window& w = windows_[static_cast<std::size_t>(i)];
  w.open = false;
  if (settled_samples > 0) {
    recent_level(settled_samples, w.figures.level_p99_settled, w.figures.level_max_settled);
    w.figures.level_settled_samples = settled_samples;
  }
  if (w.event < 0) return;
  ArbitrationEvent& e = events_[static_cast<std::size_t>(w.event)];
  e.switch_period = w.figures.switch_period;
  e.level_p99_before = w.figures.level_p99_before;
  e.level_max_before = w.figures.level_max_before;
  e.level_before_samples = w.figures.level_before_samples;
  e.max_change_after_switch = w.figures.max_change_after_switch;
  e.after_switch_samples = w.figures.after_switch_samples;
  e.level_p99_settled = w.figures.level_p99_settled;
  e.level_max_settled = w.figures.level_max_settled;
  e.level_settled_samples = w.figures.level_settled_samples;
}

void Arbiter::finish() noexcept {
  if (failover_now_) {
    attach_window(failover_event_.first_served_period, record(failover_event_));
    failover_now_ = false;
  }
  if (swap_pending_) record_swap();
  // Windows cut short by the end of the run: the settled level over what there is of it.
  for (int i = 0; i < kMaxOpenWindows; ++i) {
    const Window& w = windows_[static_cast<std::size_t>(i)];
    if (!w.open) continue;
    if (w.event < 0) {
      windows_[static_cast<std::size_t>(i)].open = false;
      continue;
    }
    const std::int64_t settled = std::clamp<std::int64_t>(open_ - (w.start + kSettledFrom) + 1, 0, kSettledPeriods);
    close_window(i, settled);
  }
}

}  // namespace scara::loop

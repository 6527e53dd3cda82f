#include "scara/loop/lockstep_wait.hpp"

#include <stdexcept>
#include <string>

namespace scara::loop {

LockstepWait::LockstepWait(const ArbiterParameters& parameters, const std::vector<std::int32_t>& launched)
    : ids_(parameters.controller_ids) {
  non_finite_period_.fill(-1);
  for (const std::int32_t id : launched) {
    const int i = index_of(id);
    if (i < 0) throw std::invalid_argument("--launched-controllers: id " + std::to_string(id) + " is not an accepted id");
    launched_[static_cast<std::size_t>(i)] = true;
  }
}

void LockstepWait::join(std::int32_t id, std::int64_t first_period) {
  const int i = index_of(id);
  if (i < 0) throw std::invalid_argument("scheduled swap: id " + std::to_string(id) + " is not an accepted id");
  launched_[static_cast<std::size_t>(i)] = true;
  first_period_[static_cast<std::size_t>(i)] = first_period;
}

int LockstepWait::index_of(std::int32_t id) const noexcept {
  for (std::size_t i = 0; i < ids_.size(); ++i) {
    if (ids_[i] == id) return static_cast<int>(i);
  }
  return -1;
}

bool LockstepWait::expects(const Arbiter& arbiter, const FaultSchedule& faults, std::int32_t id,
                           std::int64_t period) const noexcept {
  const int i = index_of(id);
  if (i < 0) return false;
  const auto index = static_cast<std::size_t>(i);
  return ((launched_[index] && period >= first_period_[index]) || arbiter.registered(id)) && !dead_[index] &&
         faults.sends_answer(id, period);
}

bool LockstepWait::answered(const Arbiter& arbiter, const FaultSchedule& faults, std::size_t index) const noexcept {
  const std::int64_t k = arbiter.open();
  return arbiter.answered(ids_[index]) || (non_finite_period_[index] == k && faults.non_finite(ids_[index], k));
}

bool LockstepWait::complete(const Arbiter& arbiter, const FaultSchedule& faults) const noexcept {
  for (std::size_t i = 0; i < ids_.size(); ++i) {
    if (expects(arbiter, faults, ids_[i], arbiter.open()) && !answered(arbiter, faults, i)) return false;
  }
  return true;
}

int LockstepWait::expire(const Arbiter& arbiter, const FaultSchedule& faults) noexcept {
  int count = 0;
  for (std::size_t i = 0; i < ids_.size(); ++i) {
    if (expects(arbiter, faults, ids_[i], arbiter.open()) && !answered(arbiter, faults, i)) {
      dead_[i] = true;
      ++count;
    }
  }
  return count;
}

void LockstepWait::heard_from(std::int32_t id) noexcept {
  const int i = index_of(id);
  if (i >= 0) dead_[static_cast<std::size_t>(i)] = false;
}

void LockstepWait::left(std::int32_t id) noexcept {
  const int i = index_of(id);
  if (i >= 0) dead_[static_cast<std::size_t>(i)] = true;
}

bool LockstepWait::dead(std::int32_t id) const noexcept {
  const int i = index_of(id);
  return i >= 0 && dead_[static_cast<std::size_t>(i)];
}

void LockstepWait::non_finite_answer(std::int32_t id, std::int64_t period) noexcept {
  const int i = index_of(id);
  if (i < 0) return;
  auto& newest = non_finite_period_[static_cast<std::size_t>(i)];
  if (period > newest) newest = period;
}

}  // namespace scara::loop

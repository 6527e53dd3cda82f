#include "scara/loop/swap_schedule.hpp"

#include <cmath>
#include <stdexcept>

namespace scara::loop {

std::int64_t join_period(double at_s, double period_s) {
  if (!std::isfinite(at_s) || at_s < 0.0) {
    throw std::invalid_argument("swap time " + std::to_string(at_s) + " s: must be finite and >= 0");
  }
  if (!std::isfinite(period_s) || period_s <= 0.0) {
    throw std::invalid_argument("control period " + std::to_string(period_s) + " s: must be finite and > 0");
  }
  return static_cast<std::int64_t>(std::llround(at_s / period_s));
}

ScheduledSwap schedule_swap(std::int32_t controller_id, double at_s, std::int64_t settle, double period_s) {
  if (controller_id < 0) throw std::invalid_argument("swap controller id " + std::to_string(controller_id) + ": must be >= 0");
  if (settle < 1) throw std::invalid_argument("settle " + std::to_string(settle) + ": must be >= 1");
  ScheduledSwap swap;
  swap.controller_id = controller_id;
  swap.join_period = join_period(at_s, period_s);
  swap.promote_period = swap.join_period + settle;
  return swap;
}

ScheduledSwap parse_scheduled_swap(const std::string& text, double period_s) {
  const auto fail = [&](const std::string& rule) -> ScheduledSwap {
    throw std::invalid_argument("--scheduled-swap '" + text + "': " + rule + " (form: ID:T:SETTLE, e.g. 2:3.0:1000)");
  };
  const auto first = text.find(':');
  const auto second = first == std::string::npos ? std::string::npos : text.find(':', first + 1);
  if (second == std::string::npos) return fail("expected three fields");
  std::size_t used = 0;
  long id = 0, settle = 0;
  double at_s = 0.0;
  try {
    id = std::stol(text.substr(0, first), &used);
    if (used != first) return fail("ID must be an integer");
    at_s = std::stod(text.substr(first + 1, second - first - 1), &used);
    if (used != second - first - 1) return fail("T must be a number of seconds");
    settle = std::stol(text.substr(second + 1), &used);
    if (used != text.size() - second - 1) return fail("SETTLE must be an integer");
  } catch (const std::logic_error&) {
    return fail("ID and SETTLE must be integers, T a number of seconds");
  }
  try {
    return schedule_swap(static_cast<std::int32_t>(id), at_s, settle, period_s);
  } catch (const std::invalid_argument& error) {
    return fail(error.what());
  }
}

void check_scheduled_swaps(const std::vector<ScheduledSwap>& swaps, std::int32_t initial_active) {
  for (std::size_t i = 0; i < swaps.size(); ++i) {
    if (swaps[i].controller_id == initial_active) {
      throw std::invalid_argument("scheduled swap to id " + std::to_string(initial_active) +
                                  ": that id is the initial active controller");
    }
    for (std::size_t j = 0; j < i; ++j) {
      if (swaps[i].controller_id == swaps[j].controller_id) {
        throw std::invalid_argument("scheduled swap: id " + std::to_string(swaps[i].controller_id) + " joins twice");
      }
    }
  }
}

}  // namespace scara::loop

#pragma once
/// A scripted hot swap (`--swap-at T:KIND`) as periods, the same in every deterministic mode.
///
/// A swap at sim time T with settle count S: the new controller joins at period J = round(T / T_s)
/// (it answers state J first, its filters and weights starting from reset there) and is asked to
/// become active before period J + S opens; the arbiter makes it active at J + S if it answered
/// J + S − 1 (loop::Arbiter, promotion). In-process the loop runs it from J. Over DDS the launcher
/// starts its process with the others (`scara_controller --join-at T`: no answer before J) and the
/// plant requests the promotion itself before J + S, in lockstep and in realtime; in lockstep it
/// also expects its answers from J on (loop::LockstepWait::join: period J is held until it has
/// answered), so the swap happens at J + S on every run. In realtime it happens at J + S unless
/// the new controller left J + S − 1 unanswered (then at the first period after one it answered).
///
/// Pure: no clock, no I/O.

#include <cstdint>
#include <string>
#include <vector>

namespace scara::loop {

struct ScheduledSwap {
  std::int32_t controller_id = -1;
  std::int64_t join_period = 0;     ///< J: the first state it answers
  std::int64_t promote_period = 0;  ///< J + S: promotion requested before this period opens
};

/// J = round(at_s / period_s), J + settle. Throws std::invalid_argument naming the value and the
/// rule (at_s finite and ≥ 0, settle ≥ 1, period_s > 0).
ScheduledSwap schedule_swap(std::int32_t controller_id, double at_s, std::int64_t settle, double period_s);

/// The first period a controller joining at sim time at_s answers: round(at_s / period_s).
std::int64_t join_period(double at_s, double period_s);

/// Parses "ID:T:SETTLE" (the plant's --scheduled-swap), e.g. "2:3.0:1000". Throws
/// std::invalid_argument naming the text and the rule.
ScheduledSwap parse_scheduled_swap(const std::string& text, double period_s);

/// Every swap's ID is distinct and none is `initial_active`. Throws std::invalid_argument naming
/// the id.
void check_scheduled_swaps(const std::vector<ScheduledSwap>& swaps, std::int32_t initial_active);

}  // namespace scara::loop

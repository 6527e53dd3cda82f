#include "scara/loop/decision_record.hpp"

namespace scara::loop {

DecisionRecord record_of(const Arbiter& arbiter, const CommandLossPolicy& command_loss) {
  DecisionRecord r;
  r.misses = arbiter.misses();
  r.max_consecutive_misses = arbiter.max_consecutive_misses();
  r.last_miss_period = arbiter.last_miss_period();
  r.longest_gap_end = arbiter.longest_gap_end();
  r.served_by_standby = arbiter.served_by_standby();
  r.promotion_requests = arbiter.promotion_requests();
  r.slew_limited_periods = arbiter.slew_limited_periods();
  r.final_active_id = arbiter.active();
  r.rejected = arbiter.rejections();
  for (int i = 0; i < arbiter.event_count(); ++i) r.events.push_back(arbiter.event(i));
  r.command_loss = command_loss.parameters();
  r.held_periods = command_loss.held_periods();
  r.ramped_periods = command_loss.ramped_periods();
  r.stopped_periods = command_loss.stopped_periods();
  r.waiting_periods = command_loss.waiting_periods();
  r.stop_period = command_loss.stop_period();
  return r;
}

}  // namespace scara::loop

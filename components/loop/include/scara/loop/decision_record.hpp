#pragma once
/// What the loop decided over a run: the arbiter's and the command-loss policy's figures in one
/// struct. The in-process loop returns it, the plant publishes it in its final Metrics, the monitor
/// and scara_inproc write it into report.json ("arbitration", "command_loss", deadline misses,
/// rejections) with the same writer: one definition for every mode.

#include <cstdint>
#include <vector>

#include "scara/loop/arbiter.hpp"
#include "scara/loop/command_loss.hpp"

namespace scara::loop {

struct DecisionRecord {
  std::uint64_t misses = 0;                 ///< periods with no accepted answer (deadline misses)
  std::uint64_t max_consecutive_misses = 0;
  std::int64_t last_miss_period = -1;
  std::int64_t longest_gap_end = -1;        ///< the last period of the longest run of misses
  std::uint64_t served_by_standby = 0;
  std::uint64_t promotion_requests = 0;
  std::uint64_t slew_limited_periods = 0;   ///< periods the arbiter's fallback slew limit clipped
  std::int32_t final_active_id = -1;
  RejectionCounts rejected;
  std::vector<ArbitrationEvent> events;
  CommandLossParameters command_loss;
  std::uint64_t held_periods = 0, ramped_periods = 0, stopped_periods = 0, waiting_periods = 0;
  std::int64_t stop_period = -1;            ///< the latched command-loss stop; −1: none
};

/// The record of a run (allocates: the events). Call after Arbiter::finish().
DecisionRecord record_of(const Arbiter& arbiter, const CommandLossPolicy& command_loss);

}  // namespace scara::loop

#pragma once
// What the monitor lost and how far behind it fell: the `overload` verdict of report.json
// (issue 27 item 3, docs/fault-campaign.md "How much the monitor needs").
//
// The loop's writers keep the last N samples (KEEP_LAST). A monitor that falls more than N
// periods behind a writer finds the samples it did not take overwritten: a reliable reader then
// sees a sequence gap, never a late sample. So a loss after joining means the monitor did not
// keep up, and the report says `overloaded`, with the periods that show it:
//   - per stream (state k, reference k, the plant's decision k): how many periods lost, the
//     first and the last;
//   - the trace rows missing: a row needs state k and reference k (a lost decision only repeats
//     the previous torque in its row), so these are exactly the periods absent from trace.csv;
//   - the monitor's lag: the age of each state it took, in periods (taken - sent) / T, counted
//     only for states sent after it began listening (the history a late joiner is handed first
//     is old by construction, not lag).
// Pure (std only): periods, ages and arrivals are inputs; no clock, no DDS.

#include <algorithm>
#include <cstdint>

namespace scara {

/// A set of periods, told by its size and its first and last member (-1: empty). Periods are
/// added in increasing order (the ledger settles them so).
struct PeriodSpan {
  std::uint64_t count = 0;
  std::int64_t first = -1, last = -1;

  void add(std::uint64_t period) noexcept {
    const auto k = static_cast<std::int64_t>(period);
    if (count++ == 0) first = k;
    last = k;
  }
};

/// The monitor's losses after joining, and its lag. One per monitor; the node settles each period
/// once, in period order, when its samples are in or known lost.
class LossLedger {
 public:
  /// Period `k` is settled: which of its three samples reached the monitor.
  void settle(std::uint64_t k, bool has_state, bool has_reference, bool has_decision) noexcept {
    if (!has_state) state_.add(k);
    if (!has_reference) reference_.add(k);
    if (!has_decision) decision_.add(k);
    if (!has_state || !has_reference || !has_decision) any_.add(k);
    if (!has_state || !has_reference) rows_missing_.add(k);
  }

  /// A state taken `age_periods` periods after the plant sent it (taken - sent, over T). Only
  /// states sent after the monitor began listening count (see the header).
  void on_state_taken(double age_periods) noexcept {
    max_lag_periods_ = std::max(max_lag_periods_, age_periods);
  }

  /// Any sample of a settled period lost: the monitor fell behind a writer's history.
  bool overloaded() const noexcept { return any_.count > 0; }
  std::uint64_t lost_samples() const noexcept { return state_.count + reference_.count + decision_.count; }

  const PeriodSpan& state() const noexcept { return state_; }
  const PeriodSpan& reference() const noexcept { return reference_; }
  const PeriodSpan& decision() const noexcept { return decision_; }
  const PeriodSpan& any() const noexcept { return any_; }                    ///< a period with any sample lost
  const PeriodSpan& rows_missing() const noexcept { return rows_missing_; }  ///< periods without a trace row
  double max_lag_periods() const noexcept { return max_lag_periods_; }

 private:
  PeriodSpan state_, reference_, decision_, any_, rows_missing_;
  double max_lag_periods_ = 0.0;
};

}  // namespace scara

#pragma once
/// The live view's core (std and Eigen only, no DDS, no clock reads): the loop's per-period samples
/// in, decimated buckets and deadline-miss events out, for a browser that cannot take 1 kHz
/// (docs/dashboard.md). scara_dashboard_feed feeds it what arrives on the wire.
///
/// Decimation, per bucket of N consecutive periods [bN, (b+1)N) and per joint j, the min and the
/// max of each channel over the periods of the bucket that carry it:
///   q_j(k)      JointState k's position
///   q_dj(k)     JointReference k's position
///   e_j(k)      q_j(k) − q_dj(k), for the periods with both
///   τ_j(k)      LoopDecision k's torque (the one the plant applied in period k)
/// A min/max pair per bucket keeps every extreme (a one-period torque spike survives any N), which
/// plain subsampling would drop. Latency: state k carries period k−1's (state sent → command
/// accepted); at each bucket's close the bucket reports the p50 and p99 (nearest rank,
/// scara/common/nearest_rank.hpp) of the last `latency_window` latencies received (rolling).
///
/// Deadline misses: JointState.deadline_misses is the plant's cumulative count before period k, so
/// a growth of d between consecutive received states k' < k locates d misses in the periods just
/// before k. Each gets its cause (loop/miss_cause.hpp: host when the plant woke for that period at
/// least the slack f·T late, else the loop; lockstep: always the loop) and its source (the active
/// controller of that period: the one whose answer was due).
///
/// A bucket closes once a sample `reorder_slack` periods past its end arrived (best-effort readers
/// deliver out of order only within the transport's window), or at finish(). A sample for a period
/// of a closed bucket is counted in late_samples() and otherwise ignored. Everything is preallocated
/// at construction; the on_* calls allocate nothing.

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "scara/common/nearest_rank.hpp"
#include "scara/common/types.hpp"
#include "scara/loop/miss_cause.hpp"

namespace scara {

/// Min and max of one channel per joint over one bucket; `count` periods contributed.
struct JointRange {
  JointVector min = JointVector::Constant(std::numeric_limits<double>::infinity());
  JointVector max = JointVector::Constant(-std::numeric_limits<double>::infinity());
  std::uint32_t count = 0;

  void add(const JointVector& v) noexcept {
    if (!v.allFinite()) return;  // a non-finite sample never reaches the page (its row is counted as lost)
    min = min.cwiseMin(v);
    max = max.cwiseMax(v);
    ++count;
  }
};

/// One decimated bucket of N periods.
struct LiveBucket {
  std::uint64_t first_period = 0;
  std::uint32_t periods = 0;       ///< N
  JointRange q, q_desired, error, torque;
  std::int64_t latency_p50_ns = -1, latency_p99_ns = -1;  ///< rolling, at the close; -1: no latency yet
  std::uint32_t missing_states = 0, missing_references = 0, missing_decisions = 0;
  std::int32_t active_id = -1;     ///< the active controller after the bucket's last decision
};

/// One located deadline miss.
struct LiveMiss {
  std::uint64_t period = 0;
  loop::MissCause cause = loop::MissCause::kLoop;
  std::int32_t source_id = -1;     ///< the active controller of that period; -1: not known yet
};

class LiveView {
 public:
  struct Config {
    std::uint32_t periods_per_bucket = 20;  ///< N: 50 buckets/s at 1 kHz in realtime
    std::uint32_t reorder_slack = 64;       ///< periods past a bucket's end before it closes
    std::uint32_t latency_window = 1000;    ///< latencies in the rolling p50/p99
    std::int64_t slack_ns = 900'000;        ///< f·T of the plant (--deadline-fraction · period)
    bool realtime = false;                  ///< false: every miss is the loop's (lockstep has no clock)
    std::size_t pending_capacity = 4096;    ///< closed buckets / misses held until take_*()
  };

  explicit LiveView(const Config& config) : config_(config) {
    if (config_.periods_per_bucket == 0) throw std::invalid_argument("LiveView: periods_per_bucket must be >= 1");
    if (config_.latency_window == 0) throw std::invalid_argument("LiveView: latency_window must be >= 1");
    window_ = 2 * (config_.periods_per_bucket + config_.reorder_slack) + 2;
    rows_.resize(window_);
    latencies_.assign(config_.latency_window, 0);
    scratch_.reserve(config_.latency_window);
    buckets_.reserve(config_.pending_capacity);
    misses_.reserve(config_.pending_capacity);
  }

  /// JointState k: q(k); period k−1's latency (< 0: none) and the plant's misses before k; how late
  /// the plant woke for k.
  void on_state(std::uint64_t k, const JointVector& q, std::int64_t previous_latency_ns,
                std::uint64_t deadline_misses_before, std::int64_t wake_late_ns) noexcept {
    Row* row = row_for(k);
    if (row == nullptr) return;
    if (row->has_state) return;  // a duplicate (a lockstep re-send)
    row->has_state = true;
    row->q = q;
    row->wake_late_ns = wake_late_ns;
    note_loop(k);
    if (k > 0 && previous_latency_ns >= 0) {
      latencies_[latency_next_ % latencies_.size()] = previous_latency_ns;
      ++latency_next_;
    }
    locate_misses(k, deadline_misses_before);
  }

  /// JointReference k: q_d(k).
  void on_reference(std::uint64_t k, const JointVector& q_desired) noexcept {
    Row* row = row_for(k);
    if (row == nullptr || row->has_reference) return;
    row->has_reference = true;
    row->q_desired = q_desired;
  }

  /// LoopDecision k: the torque applied in period k and the active controller after it.
  void on_decision(std::uint64_t k, const JointVector& torque, std::int32_t active_id) noexcept {
    Row* row = row_for(k);
    if (row == nullptr || row->has_decision) return;
    row->has_decision = true;
    row->torque = torque;
    row->active_id = active_id;
    last_active_ = active_id;
    note_loop(k);
  }

  /// The run ended: closes every open bucket up to the newest state or decision (trajgen's
  /// references run ahead of the loop by its lookahead; the periods after the last state never ran).
  void finish() noexcept {
    if (!started_ || !loop_started_) return;
    while (next_bucket_first_ <= newest_loop_) close_bucket();
  }

  /// Moves the buckets closed since the last call into `out` (cleared first), oldest first.
  void take_buckets(std::vector<LiveBucket>& out) {
    out.clear();
    out.swap(buckets_);
    buckets_.reserve(config_.pending_capacity);
  }
  /// Moves the misses located since the last call into `out` (cleared first), in period order.
  void take_misses(std::vector<LiveMiss>& out) {
    out.clear();
    out.swap(misses_);
    misses_.reserve(config_.pending_capacity);
  }

  bool started() const noexcept { return started_; }
  std::uint64_t newest_period() const noexcept { return newest_; }
  std::uint64_t late_samples() const noexcept { return late_; }                ///< for an already closed bucket
  std::uint64_t dropped_buckets() const noexcept { return dropped_buckets_; }  ///< pending was full
  std::uint64_t dropped_misses() const noexcept { return dropped_misses_; }
  loop::MissCauseCounts miss_counts() const noexcept { return counts_; }
  const Config& config() const noexcept { return config_; }

 private:
  struct Row {
    std::uint64_t period_plus_one = 0;  // 0: empty
    bool has_state = false, has_reference = false, has_decision = false;
    JointVector q = JointVector::Zero(), q_desired = JointVector::Zero(), torque = JointVector::Zero();
    std::int64_t wake_late_ns = 0;
    std::int32_t active_id = -1;
  };

  Row* row_for(std::uint64_t k) noexcept {
    const std::uint64_t n = config_.periods_per_bucket;
    if (!started_) {
      started_ = true;
      next_bucket_first_ = k - k % n;  // a feed that joins late starts at the bucket it joined in
      newest_ = k;
    }
    if (k < next_bucket_first_) {
      ++late_;
      return nullptr;
    }
    if (k > newest_) newest_ = k;
    // Close what the slack allows, and whatever the ring needs to hold k.
    while (newest_ >= next_bucket_first_ + n + config_.reorder_slack || k >= next_bucket_first_ + window_) {
      close_bucket();
    }
    Row& row = rows_[k % window_];
    if (row.period_plus_one != k + 1) row = Row{k + 1};
    return &row;
  }

  void note_loop(std::uint64_t k) noexcept {
    if (!loop_started_ || k > newest_loop_) newest_loop_ = k;
    loop_started_ = true;
  }

  const Row* stored(std::uint64_t k) const noexcept {
    const Row& row = rows_[k % window_];
    return row.period_plus_one == k + 1 ? &row : nullptr;
  }

  void close_bucket() noexcept {
    const std::uint64_t n = config_.periods_per_bucket;
    LiveBucket b;
    b.first_period = next_bucket_first_;
    b.periods = static_cast<std::uint32_t>(n);
    for (std::uint64_t k = next_bucket_first_; k < next_bucket_first_ + n; ++k) {
      const Row* row = stored(k);
      const bool state = row != nullptr && row->has_state, reference = row != nullptr && row->has_reference;
      const bool decision = row != nullptr && row->has_decision;
      if (state) b.q.add(row->q);
      if (reference) b.q_desired.add(row->q_desired);
      if (state && reference) b.error.add(row->q - row->q_desired);
      if (decision) {
        b.torque.add(row->torque);
        b.active_id = row->active_id;
      }
      b.missing_states += state ? 0 : 1;
      b.missing_references += reference ? 0 : 1;
      b.missing_decisions += decision ? 0 : 1;
    }
    if (b.active_id < 0) b.active_id = last_active_;
    percentiles(b);
    if (buckets_.size() < config_.pending_capacity) {
      buckets_.push_back(b);  // within the reserved capacity: no allocation
    } else {
      ++dropped_buckets_;
    }
    next_bucket_first_ += n;
  }

  void percentiles(LiveBucket& b) noexcept {
    const std::size_t have = static_cast<std::size_t>(std::min<std::uint64_t>(latency_next_, latencies_.size()));
    if (have == 0) return;
    scratch_.assign(latencies_.begin(), latencies_.begin() + static_cast<std::ptrdiff_t>(have));
    const auto at = [&](double p) {  // the project's one percentile: nearest rank
      const auto i = static_cast<std::size_t>(nearest_rank(p, have) - 1);
      std::nth_element(scratch_.begin(), scratch_.begin() + static_cast<std::ptrdiff_t>(i), scratch_.end());
      return scratch_[i];
    };
    b.latency_p50_ns = at(0.50);
    b.latency_p99_ns = at(0.99);
  }

  void locate_misses(std::uint64_t k, std::uint64_t misses_before) noexcept {
    if (have_misses_ && misses_before > last_misses_ && k > last_misses_period_) {
      // d misses between the previous received state and this one: periods k−d … k−1.
      const std::uint64_t d = std::min<std::uint64_t>(misses_before - last_misses_, k - last_misses_period_);
      for (std::uint64_t m = k - d; m < k; ++m) add_miss(m);
    }
    if (!have_misses_ || k > last_misses_period_) {
      have_misses_ = true;
      last_misses_ = misses_before;
      last_misses_period_ = k;
    }
  }

  void add_miss(std::uint64_t m) noexcept {
    const Row* row = stored(m);
    LiveMiss miss;
    miss.period = m;
    const std::int64_t late = row != nullptr && row->has_state ? row->wake_late_ns : 0;
    miss.cause = config_.realtime ? loop::classify_miss(late, config_.slack_ns) : loop::MissCause::kLoop;
    // The active of period m: the decision of m − 1 says who was active going into m.
    const Row* before = m > 0 ? stored(m - 1) : nullptr;
    miss.source_id = before != nullptr && before->has_decision ? before->active_id : last_active_;
    counts_.add(miss.cause);
    if (misses_.size() < config_.pending_capacity) {
      misses_.push_back(miss);
    } else {
      ++dropped_misses_;
    }
  }

  Config config_;
  std::uint64_t window_ = 0;
  std::vector<Row> rows_;
  std::vector<std::int64_t> latencies_, scratch_;
  std::uint64_t latency_next_ = 0;
  std::vector<LiveBucket> buckets_;
  std::vector<LiveMiss> misses_;
  bool started_ = false, loop_started_ = false;
  std::uint64_t newest_loop_ = 0;
  std::uint64_t next_bucket_first_ = 0, newest_ = 0, late_ = 0;
  std::uint64_t dropped_buckets_ = 0, dropped_misses_ = 0;
  bool have_misses_ = false;
  std::uint64_t last_misses_ = 0, last_misses_period_ = 0;
  std::int32_t last_active_ = -1;
  loop::MissCauseCounts counts_;
};

}  // namespace scara

#pragma once
// The monitor's timing core (std only, no DDS): deadline misses from every source kept apart,
// each with its time; loop latency and plant wake-up jitter histograms; each controller's
// compute time per update. The monitor node feeds it what arrives on the wire (docs/report-schema.md).
//
// Sources of a miss (MissSource), never mixed:
//   plant          a period the plant counted as a deadline miss (its authoritative count). Located
//                  exactly from JointState.deadline_misses, the plant's cumulative count before
//                  period k: if it grows by one from state k-1 to state k, period k-1 missed.
//   state_gap      a period whose JointState never reached the monitor (sequence gap).
//   state_late     a JointState that arrived more than `late_after_ns` after the previous one
//                  (inter-arrival against the period; realtime only).
//   reference_gap, reference_late   the same for JointReference.
// Events are stored up to `capacity` (preallocated); beyond that they are still counted.

#include <algorithm>
#include <array>
#include <cstdint>
#include <map>
#include <vector>

#include "scara/common/latency_histogram.hpp"

namespace scara {

enum class MissSource : int { kPlant = 0, kStateGap, kStateLate, kReferenceGap, kReferenceLate };
inline constexpr int kMissSourceCount = 5;

inline const char* source_name(MissSource source) noexcept {
  switch (source) {
    case MissSource::kPlant: return "plant";
    case MissSource::kStateGap: return "state_gap";
    case MissSource::kStateLate: return "state_late";
    case MissSource::kReferenceGap: return "reference_gap";
    case MissSource::kReferenceLate: return "reference_late";
  }
  return "unknown";
}

struct MissEvent {
  double t_s = 0.0;             // sim time of the period (period · T)
  std::int64_t period = 0;
  MissSource source = MissSource::kPlant;
  std::int64_t mono_ns = -1;    // CLOCK_MONOTONIC: plant's send time of that state (plant), or arrival time
  std::int64_t detail_ns = 0;   // *_late: the inter-arrival time; otherwise 0
};

class MissTimeline {
 public:
  explicit MissTimeline(std::size_t capacity = 100000) : capacity_(capacity) { events_.reserve(capacity); }

  void add(const MissEvent& event) noexcept {
    ++counts_[static_cast<std::size_t>(event.source)];
    if (events_.size() < capacity_) {
      events_.push_back(event);  // within the reserved capacity: no allocation
    } else {
      ++dropped_;
    }
  }
  std::uint64_t count(MissSource source) const noexcept { return counts_[static_cast<std::size_t>(source)]; }
  const std::vector<MissEvent>& events() const noexcept { return events_; }
  std::uint64_t dropped() const noexcept { return dropped_; }  // counted, not stored
  std::uint64_t total() const noexcept {
    std::uint64_t sum = 0;
    for (const auto c : counts_) sum += c;
    return sum;
  }
  // Longest run of consecutive periods of `source` among the stored events.
  std::uint64_t longest_run(MissSource source) const noexcept {
    std::uint64_t longest = 0, run = 0;
    std::int64_t previous = -2;
    for (const auto& e : events_) {
      if (e.source != source) continue;
      run = e.period == previous + 1 ? run + 1 : 1;
      previous = e.period;
      longest = std::max(longest, run);
    }
    return longest;
  }

 private:
  std::size_t capacity_;
  std::vector<MissEvent> events_;
  std::array<std::uint64_t, kMissSourceCount> counts_{};
  std::uint64_t dropped_ = 0;
};

// One sequenced stream (seq = period): gaps, duplicates, inter-arrival times.
class StreamWatch {
 public:
  struct Arrival {
    std::uint64_t missing_before = 0;  // periods skipped just before this sample (gap)
    bool late = false;                 // inter-arrival > late_after_ns (when checked)
    std::int64_t interarrival_ns = 0;
    bool in_order = true;              // false: duplicate or older than the newest seen (ignored)
  };

  // Inter-arrival is checked only when `check_interarrival` and for seq > check_after_seq (e.g. the
  // references trajgen publishes ahead before the loop starts arrive in a burst long before the rest).
  StreamWatch(std::int64_t late_after_ns, bool check_interarrival, std::int64_t check_after_seq = 0)
      : late_after_ns_(late_after_ns), check_(check_interarrival), check_after_(check_after_seq),
        interarrival_(10'000, 100'000) {}  // 10 µs bins up to 1 s

  Arrival on_arrival(std::uint64_t seq, std::int64_t arrival_ns) noexcept {
    Arrival a;
    if (!started_) {
      started_ = true;
      first_ = last_ = seq;
      last_arrival_ns_ = arrival_ns;
      ++received_;
      return a;
    }
    if (seq <= last_) {
      ++out_of_order_;
      a.in_order = false;
      return a;
    }
    ++received_;
    a.missing_before = seq - last_ - 1;
    missing_ += a.missing_before;
    a.interarrival_ns = arrival_ns - last_arrival_ns_;
    if (check_ && static_cast<std::int64_t>(seq) > check_after_) {
      interarrival_.add(a.interarrival_ns);
      if (a.interarrival_ns > late_after_ns_) {
        a.late = true;
        ++late_;
      }
    }
    last_ = seq;
    last_arrival_ns_ = arrival_ns;
    return a;
  }

  bool started() const noexcept { return started_; }
  std::uint64_t first_seq() const noexcept { return first_; }
  std::uint64_t last_seq() const noexcept { return last_; }
  std::uint64_t received() const noexcept { return received_; }
  std::uint64_t missing() const noexcept { return missing_; }
  std::uint64_t late() const noexcept { return late_; }
  std::uint64_t out_of_order() const noexcept { return out_of_order_; }
  const LatencyHistogram& interarrival() const noexcept { return interarrival_; }
  std::int64_t late_after_ns() const noexcept { return late_after_ns_; }

 private:
  std::int64_t late_after_ns_;
  bool check_;
  std::int64_t check_after_;
  bool started_ = false;
  std::uint64_t first_ = 0, last_ = 0, received_ = 0, missing_ = 0, late_ = 0, out_of_order_ = 0;
  std::int64_t last_arrival_ns_ = 0;
  LatencyHistogram interarrival_;
};

// Everything timing-related the monitor learns, fed by the node.
class TimingMonitor {
 public:
  struct Config {
    std::int64_t period_ns = 1'000'000;
    std::int64_t late_after_ns = 2'000'000;  // an arrival > 2 periods after the previous one is late
    bool realtime = true;                    // inter-arrival is meaningless in lockstep
    std::int64_t reference_lookahead = 32;   // references 0..L-1 are published before the loop
    std::size_t event_capacity = 100000;
  };

  explicit TimingMonitor(const Config& config)
      : config_(config),
        states_(config.late_after_ns, config.realtime),
        references_(config.late_after_ns, config.realtime, config.reference_lookahead),
        timeline_(config.event_capacity),
        latency_(1000, 20000),  // 1 µs bins up to 20 ms
        wake_late_(1000, 20000) {}

  // JointState k: `send_ns` its plant send time, `previous_latency_ns` the plant's latency of
  // period k-1 (< 0: none), `plant_misses_before` the plant's cumulative misses before period k,
  // `wake_late_ns` how late the plant woke for period k (realtime).
  void on_state(std::uint64_t k, std::int64_t arrival_ns, std::int64_t send_ns, std::int64_t previous_latency_ns,
                std::uint64_t plant_misses_before, std::int64_t wake_late_ns) noexcept {
    const bool first = !states_.started();
    const StreamWatch::Arrival a = states_.on_arrival(k, arrival_ns);
    if (!a.in_order) return;
    if (config_.realtime) wake_late_.add(wake_late_ns);
    if (first) {
      plant_misses_before_join_ = plant_misses_before;
    } else {
      const std::uint64_t grown = plant_misses_before - last_plant_misses_;
      if (a.missing_before == 0 && grown == 1) {
        add(MissSource::kPlant, k - 1, last_state_send_ns_, 0);
      } else if (grown > 0) {
        unlocated_plant_misses_ += grown;  // they happened in periods whose states we did not get
      }
      for (std::uint64_t g = 0; g < a.missing_before && g < 100000; ++g) {
        add(MissSource::kStateGap, k - a.missing_before + g, arrival_ns, 0);
      }
      if (a.late) {
        add(MissSource::kStateLate, k, arrival_ns, a.interarrival_ns);
        late_state_periods_ += static_cast<std::uint64_t>(a.interarrival_ns / config_.period_ns) - 1;
      }
    }
    if (previous_latency_ns >= 0) latency_.add(previous_latency_ns);  // period k-1, answered
    last_plant_misses_ = plant_misses_before;
    last_state_send_ns_ = send_ns;
  }

  void on_reference(std::uint64_t k, std::int64_t arrival_ns) noexcept {
    const StreamWatch::Arrival a = references_.on_arrival(k, arrival_ns);
    if (!a.in_order) return;
    for (std::uint64_t g = 0; g < a.missing_before && g < 100000; ++g) {
      add(MissSource::kReferenceGap, k - a.missing_before + g, arrival_ns, 0);
    }
    if (a.late) add(MissSource::kReferenceLate, k, arrival_ns, a.interarrival_ns);
  }

  // The plant's final figures: total periods and misses. Locates a miss of the last period (no
  // state follows it) and counts what the monitor cannot place.
  void finish(std::uint64_t periods, std::uint64_t plant_misses_total) noexcept {
    if (finished_) return;
    finished_ = true;
    if (!states_.started()) {
      unlocated_plant_misses_ += plant_misses_total;
      return;
    }
    const std::uint64_t after = plant_misses_total >= last_plant_misses_ ? plant_misses_total - last_plant_misses_ : 0;
    const std::uint64_t last = states_.last_seq();
    if (after == 1 && last + 1 == periods) {
      add(MissSource::kPlant, last, last_state_send_ns_, 0);
    } else {
      unlocated_plant_misses_ += after;
    }
    for (std::uint64_t k = last + 1; k < periods && k < last + 100001; ++k) {
      add(MissSource::kStateGap, k, -1, 0);  // never arrived at all
    }
  }

  const Config& config() const noexcept { return config_; }
  const StreamWatch& states() const noexcept { return states_; }
  const StreamWatch& references() const noexcept { return references_; }
  const MissTimeline& timeline() const noexcept { return timeline_; }
  const LatencyHistogram& latency() const noexcept { return latency_; }
  const LatencyHistogram& wake_late() const noexcept { return wake_late_; }
  std::uint64_t plant_misses_seen() const noexcept { return last_plant_misses_; }  // cumulative, newest state
  std::uint64_t plant_misses_before_join() const noexcept { return plant_misses_before_join_; }
  std::uint64_t unlocated_plant_misses() const noexcept { return unlocated_plant_misses_; }
  std::uint64_t late_state_periods() const noexcept { return late_state_periods_; }

 private:
  void add(MissSource source, std::uint64_t period, std::int64_t mono_ns, std::int64_t detail_ns) noexcept {
    timeline_.add(MissEvent{static_cast<double>(period) * static_cast<double>(config_.period_ns) * 1e-9,
                            static_cast<std::int64_t>(period), source, mono_ns, detail_ns});
  }

  Config config_;
  StreamWatch states_;
  StreamWatch references_;
  MissTimeline timeline_;
  LatencyHistogram latency_;
  LatencyHistogram wake_late_;
  std::uint64_t last_plant_misses_ = 0, plant_misses_before_join_ = 0, unlocated_plant_misses_ = 0;
  std::uint64_t late_state_periods_ = 0;
  std::int64_t last_state_send_ns_ = -1;
  bool finished_ = false;
};

}  // namespace scara

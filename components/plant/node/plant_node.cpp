#include "plant_node.hpp"

#include <algorithm>
#include <cmath>

#include <fastdds/dds/subscriber/SampleInfo.hpp>

#include "conversions.hpp"
#include "scara/command_checks.hpp"
#include "scara/dds/clock.hpp"
#include "scara/dds/signals.hpp"
#include "scara/inproc/closed_loop.hpp"
#include "scara_msgsPubSubTypes.h"

namespace scara::plant_node {

using namespace eprosima::fastdds::dds;

class PlantNode::CommandListener : public DataReaderListener {
 public:
  explicit CommandListener(PlantNode& node) : node_(node) {}
  void on_data_available(DataReader* reader) override {
    SampleInfo info;
    while (reader->take_next_sample(&command_, &info) == ReturnCode_t::RETCODE_OK) {
      if (info.valid_data) node_.on_command(command_);
    }
  }

 private:
  PlantNode& node_;
  msg::TorqueCommand command_;  // reused: taking a sample allocates nothing
};

class PlantNode::MonitorListener : public DataReaderListener {
 public:
  explicit MonitorListener(PlantNode& node) : node_(node) {}
  void on_data_available(DataReader* reader) override {
    SampleInfo info;
    while (reader->take_next_sample(&status_, &info) == ReturnCode_t::RETCODE_OK) {
      if (!info.valid_data) continue;
      node_.monitor_rows_.store(status_.rows_recorded(), std::memory_order_release);
      node_.monitor_wake_.fetch_add(1, std::memory_order_release);
      dds::futex_wake_all(node_.monitor_wake_);
    }
  }

 private:
  PlantNode& node_;
  msg::MonitorStatus status_;
};

class PlantNode::PromotionListener : public DataReaderListener {
 public:
  explicit PromotionListener(PlantNode& node) : node_(node) {}
  void on_data_available(DataReader* reader) override {
    SampleInfo info;
    while (reader->take_next_sample(&request_, &info) == ReturnCode_t::RETCODE_OK) {
      if (!info.valid_data) continue;
      node_.promotion_requests_.fetch_add(1, std::memory_order_relaxed);
      if (node_.accepted_id(request_.controller_id())) {
        node_.requested_active_.store(request_.controller_id(), std::memory_order_release);
      }
    }
  }

 private:
  PlantNode& node_;
  msg::PromotionRequest request_;
};

LatencySummary summarize_latency(std::vector<std::int64_t>& samples) {
  LatencySummary summary;
  if (samples.empty()) return summary;
  std::sort(samples.begin(), samples.end());
  const auto rank = [&](double q) {
    const auto n = samples.size();
    auto index = static_cast<std::size_t>(std::ceil(q * static_cast<double>(n)));
    index = std::clamp<std::size_t>(index, 1, n);
    return samples[index - 1];
  };
  summary.samples = samples.size();
  summary.p50_ns = rank(0.50);
  summary.p90_ns = rank(0.90);
  summary.p99_ns = rank(0.99);
  summary.p999_ns = rank(0.999);
  summary.max_ns = samples.back();
  return summary;
}

PlantNode::PlantNode(const Scenario& scenario, const dds::DdsConfig& config, Options options)
    : scenario_(scenario), config_(config), options_(std::move(options)), plant_(scenario.plant) {
  if (options_.duration_s <= 0.0) throw std::invalid_argument("--duration: must be > 0");
  if (!(options_.wake_early_s >= 0.0 && options_.wake_early_s < 0.5 * scenario_.control_period_s)) {
    throw std::invalid_argument("--wake-early-us: must be in [0, half the control period)");
  }
  if (!(options_.deadline_fraction > 0.0 && options_.deadline_fraction < 1.0)) {
    throw std::invalid_argument("--deadline-fraction: must be in (0, 1)");
  }
  if (options_.accepted_controller_ids.empty()) options_.accepted_controller_ids = config_.accepted_controller_ids;
  if (options_.initial_active_id < 0) options_.initial_active_id = options_.accepted_controller_ids.front();
  if (!accepted_id(options_.initial_active_id)) {
    throw std::invalid_argument("--active-controller: id " + std::to_string(options_.initial_active_id) +
                                " is not an accepted controller id");
  }
  if (options_.failover_after_periods <= 0) options_.failover_after_periods = config_.failover_after_periods;
  if (options_.standby_eligible_after <= 0) options_.standby_eligible_after = config_.standby_eligible_after;
  periods_ = period_count(options_.duration_s, scenario_.control_period_s);
  state_send_ns_.assign(static_cast<std::size_t>(periods_), 0);
  latency_ns_.assign(static_cast<std::size_t>(periods_), -1);

  listener_ = std::make_unique<CommandListener>(*this);
  monitor_listener_ = std::make_unique<MonitorListener>(*this);
  promotion_listener_ = std::make_unique<PromotionListener>(*this);
  participant_ = std::make_unique<dds::Participant>(config_, options_.domain, "scara_plant");
  Topic* state = participant_->topic(config_.state, TypeSupport(new msg::JointStatePubSubType()));
  Topic* command = participant_->topic(config_.command, TypeSupport(new msg::TorqueCommandPubSubType()));
  Topic* metrics = participant_->topic(config_.metrics, TypeSupport(new msg::MetricsPubSubType()));
  Topic* monitor = participant_->topic(config_.monitor_status, TypeSupport(new msg::MonitorStatusPubSubType()));
  command_reader_ = participant_->reader(
      command, config_.command.reader_profile_for(options_.clock == ClockMode::kRealtime), listener_.get());
  monitor_reader_ = participant_->reader(monitor, config_.monitor_status.reader_profile, monitor_listener_.get());
  state_writer_ = participant_->writer(state, config_.state.writer_profile);
  metrics_writer_ = participant_->writer(metrics, config_.metrics.writer_profile);
  Topic* promotion = participant_->topic(config_.promotion, TypeSupport(new msg::PromotionRequestPubSubType()));
  Topic* arbitration = participant_->topic(config_.arbitration, TypeSupport(new msg::ArbitrationStatusPubSubType()));
  promotion_reader_ = participant_->reader(promotion, config_.promotion.reader_profile, promotion_listener_.get());
  arbitration_writer_ = participant_->writer(arbitration, config_.arbitration.writer_profile);
  live_active_.store(options_.initial_active_id);
}

PlantNode::~PlantNode() {
  // Delete the DDS entities first: no listener call may run once members start going away.
  participant_.reset();
}

bool PlantNode::accepted_id(std::int32_t id) const noexcept {
  for (const std::int32_t accepted : options_.accepted_controller_ids) {
    if (accepted == id) return true;
  }
  return false;
}

int PlantNode::candidate_index(std::int32_t id) const noexcept {
  const int count = candidate_count_.load(std::memory_order_acquire);
  for (int i = 0; i < count; ++i) {
    if (candidates_[static_cast<std::size_t>(i)].id.load(std::memory_order_relaxed) == id) return i;
  }
  return -1;
}

bool PlantNode::answered(int index, std::uint64_t period) const noexcept {
  if (index < 0) return false;
  return candidates_[static_cast<std::size_t>(index)].word.load(std::memory_order_acquire) == (((period + 1) << 1) | 1U);
}

bool PlantNode::eligible(int index) const noexcept {
  if (index < 0) return false;
  const auto i = static_cast<std::size_t>(index);
  return candidates_[i].answers.load(std::memory_order_relaxed) >=
         std::max<std::uint64_t>(eligible_at_[i], static_cast<std::uint64_t>(options_.standby_eligible_after));
}

// Listener thread. Fast DDS calls one reader's listener from one thread at a time, so the
// candidate slots have a single writer. A slot's torque is written only for the open period and
// only while the slot does not hold an answer to it; the loop reads a slot's torque only when the
// slot holds a complete answer to the open period, before it opens the next one.
void PlantNode::on_command(const msg::TorqueCommand& command) noexcept {
  const std::int64_t received_ns = dds::monotonic_ns();
  if (!accepted_id(command.controller_id())) {
    rejected_unknown_.fetch_add(1, std::memory_order_relaxed);
    return;
  }
  if (!msg::torque_is_finite(command)) {
    rejected_non_finite_.fetch_add(1, std::memory_order_relaxed);
    return;
  }
  if (!msg::torque_is_within(command, config_.command_torque_bound)) {
    rejected_out_of_range_.fetch_add(1, std::memory_order_relaxed);  // never registered, never applied
    return;
  }
  int index = candidate_index(command.controller_id());
  if (index < 0) {
    const int count = candidate_count_.load(std::memory_order_relaxed);
    if (count >= kMaxControllers) {
      rejected_unknown_.fetch_add(1, std::memory_order_relaxed);  // no slot left
      return;
    }
    candidates_[static_cast<std::size_t>(count)].id.store(command.controller_id(), std::memory_order_relaxed);
    candidate_count_.store(count + 1, std::memory_order_release);
    index = count;
  }
  Candidate& candidate = candidates_[static_cast<std::size_t>(index)];
  const std::uint64_t slot = slot_.load(std::memory_order_acquire);
  const std::uint64_t open_period = slot >> 2;
  const std::uint64_t status = slot & 3U;
  const std::uint64_t last = candidate.word.load(std::memory_order_relaxed) >> 1;  // last answered period + 1
  const bool is_active = command.controller_id() == live_active_.load(std::memory_order_relaxed);
  if (command.state_seq() != open_period || last == open_period + 1) {
    if (command.state_seq() < open_period && last < command.state_seq() + 1 && is_active) {
      rejected_late_.fetch_add(1, std::memory_order_relaxed);  // the active's answer to a period already closed
    } else {
      rejected_stale_.fetch_add(1, std::memory_order_relaxed);  // old, duplicate or not yet published
    }
    return;
  }
  // The open period (possibly already closed by the loop: then this answer only proves the
  // controller alive; the loop no longer reads slots for this period).
  if (status == kClosed && is_active) rejected_late_.fetch_add(1, std::memory_order_relaxed);
  candidate.word.store((open_period + 1) << 1, std::memory_order_relaxed);  // writing
  std::atomic_thread_fence(std::memory_order_release);
  candidate.torque = torque_of(command);
  candidate.received_ns = received_ns;
  candidate.answers.store(candidate.answers.load(std::memory_order_relaxed) + 1, std::memory_order_relaxed);
  candidate.word.store(((open_period + 1) << 1) | 1U, std::memory_order_release);
  wake_.fetch_add(1, std::memory_order_release);
  dds::futex_wake_all(wake_);
}

void PlantNode::publish_arbitration(std::int32_t active, std::int32_t previous, std::uint64_t since,
                                    int reason) noexcept {
  arbitration_msg_.seq(arbitration_msg_.seq() + 1);
  arbitration_msg_.sim_time_s(static_cast<double>(since) * scenario_.control_period_s);
  arbitration_msg_.send_time_ns(dds::monotonic_ns());
  arbitration_msg_.active_controller_id(active);
  arbitration_msg_.previous_controller_id(previous);
  arbitration_msg_.since_period(since);
  arbitration_msg_.reason(reason);
  arbitration_writer_->write(&arbitration_msg_);
}

void PlantNode::record_event(const ArbitrationEvent& event) noexcept {
  const int n = event_count_.load(std::memory_order_relaxed);
  if (n >= kMaxEvents) return;
  events_[static_cast<std::size_t>(n)] = event;
  event_count_.store(n + 1, std::memory_order_release);
}

LiveFigures PlantNode::live() const {
  LiveFigures figures;
  figures.periods = live_periods_.load(std::memory_order_relaxed);
  figures.sim_time_s = static_cast<double>(figures.periods) * scenario_.control_period_s;
  figures.deadline_misses = live_misses_.load(std::memory_order_relaxed);
  figures.active_id = live_active_.load(std::memory_order_relaxed);
  figures.served_by_standby = live_served_by_standby_.load(std::memory_order_relaxed);
  // Events are complete once counted, except the trailing missed_periods of a swap (updated for
  // 10 more periods): a status snapshot may show an earlier value.
  const int n = event_count_.load(std::memory_order_acquire);
  for (int i = 0; i < n; ++i) figures.events.push_back(events_[static_cast<std::size_t>(i)]);
  const int c = candidate_count_.load(std::memory_order_acquire);
  for (int i = 0; i < c; ++i) figures.controllers.push_back(candidates_[static_cast<std::size_t>(i)].id.load());
  return figures;
}

bool PlantNode::wait_for_peers() {
  return dds::wait_until(
      [&] {
        return dds::matched_readers(state_writer_) >= options_.expect_state_readers &&
               dds::matched_readers(metrics_writer_) >= options_.expect_metrics_readers &&
               dds::matched_writers(command_reader_) >= options_.expect_command_writers &&
               dds::matched_writers(monitor_reader_) >= (options_.expect_metrics_readers > 0 ? 1 : 0);
      },
      options_.discovery_timeout_s);
}

RunFigures PlantNode::run() {
  RunFigures figures;
  figures.clock = options_.clock;
  const double period_s = scenario_.control_period_s;
  const auto period_ns = static_cast<std::int64_t>(std::llround(period_s * 1e9));
  const auto deadline_offset_ns = static_cast<std::int64_t>(std::llround(options_.deadline_fraction * period_s * 1e9));
  const auto watchdog_ns = static_cast<std::int64_t>(options_.lockstep_timeout_s * 1e9);
  const auto failover_timeout_ns = static_cast<std::int64_t>(options_.failover_timeout_s * 1e9);
  const auto grace_ns = static_cast<std::int64_t>(options_.standby_grace_s * 1e9);
  const auto failover_after = static_cast<std::uint64_t>(options_.failover_after_periods);
  const bool realtime = options_.clock == ClockMode::kRealtime;
  const auto wake_early_ns = static_cast<std::int64_t>(std::llround(options_.wake_early_s * 1e9));
  constexpr std::int64_t kSwapWindow = 10;  // a swap's missed_periods counts misses in [period, period + 10)

  plant_.reset(scenario_.initial_state);
  JointVector held = JointVector::Zero();
  std::uint64_t misses = 0;
  std::uint64_t consecutive = 0;
  std::int32_t active = options_.initial_active_id;
  std::uint64_t active_silent = 0;       // consecutive periods without the active's answer in time
  std::int64_t last_active_period = -1;  // the last period applied from the active
  std::int64_t first_served = -1;        // first period of the current silence served by a standby
  std::int64_t first_served_ns = -1;     // its answer's receive time
  std::uint64_t silent_misses = 0;
  bool swap_pending = false;             // a swap event waiting for its window to end
  ArbitrationEvent swap_event;
  publish_arbitration(active, -1, 0, 0);
  std::int64_t t0 = dds::monotonic_ns() + 2 * period_ns;  // moves on only when the schedule slips
  const std::int64_t slip_ns = static_cast<std::int64_t>(options_.slip_after_periods) * period_ns;
  const bool gate_on_monitor = options_.expect_metrics_readers > 0;
  const auto window = static_cast<std::uint64_t>(config_.lockstep_monitor_window);

  for (std::int64_t k = 0; k < periods_; ++k) {
    std::int64_t release_ns = t0 + k * period_ns;
    if (realtime) dds::sleep_then_spin_until_ns(release_ns, wake_early_ns);
    const std::int64_t wake_late_ns = realtime ? dds::monotonic_ns() - release_ns : 0;  // clock jitter
    if (realtime && options_.slip_after_periods > 0 && wake_late_ns > slip_ns) {
      // The plant itself was late by more than slip_after_periods: re-anchor rather than burst.
      const std::int64_t skipped = wake_late_ns / period_ns;
      t0 += skipped * period_ns;
      release_ns += skipped * period_ns;
      ++figures.release_slips;
      figures.slipped_periods += static_cast<std::uint64_t>(skipped);
    }
    if (dds::stop_requested()) {
      figures.interrupted = true;
      break;
    }
    const auto period = static_cast<std::uint64_t>(k);
    if (!realtime && gate_on_monitor && period > window) {
      // Lockstep flow control: stay within `window` periods of the monitor's recorded rows.
      const std::int64_t give_up = dds::monotonic_ns() + watchdog_ns;
      while (monitor_rows_.load(std::memory_order_acquire) + window < period && !dds::stop_requested()) {
        const std::uint32_t seen = monitor_wake_.load(std::memory_order_acquire);
        if (monitor_rows_.load(std::memory_order_acquire) + window >= period) break;
        const std::int64_t now = dds::monotonic_ns();
        if (now > give_up) break;  // a silent monitor does not stall the loop forever (it then loses rows)
        dds::futex_wait_until(monitor_wake_, seen, std::min(give_up, now + 100'000'000));
      }
    }
    // Hot swap: a pending promotion request takes effect now if that controller answered k - 1.
    bool swapped_now = false;
    const std::int32_t requested = requested_active_.load(std::memory_order_acquire);
    if (requested >= 0 && requested != active && k > 0 && answered(candidate_index(requested), period - 1)) {
      if (swap_pending) record_event(swap_event);
      swap_event = ArbitrationEvent{};
      swap_event.kind = EventKind::kSwap;
      swap_event.period = k;
      swap_event.from = active;
      swap_event.to = requested;
      swap_event.last_from_period = last_active_period;
      swap_pending = true;
      swapped_now = true;
      demoted_[static_cast<std::size_t>(candidate_index(requested))] = false;  // asked for: trusted again
      active = requested;
      active_silent = 0;
      first_served = -1;
      silent_misses = 0;
      live_active_.store(active, std::memory_order_relaxed);
      publish_arbitration(active, swap_event.from, period, 1);
    }
    if (requested >= 0 && requested == active) {
      std::int32_t expected = requested;
      requested_active_.compare_exchange_strong(expected, -1, std::memory_order_acq_rel);
    }

    const double t = static_cast<double>(k) * period_s;
    const std::int64_t send_ns = dds::monotonic_ns();
    state_send_ns_[static_cast<std::size_t>(k)] = send_ns;
    to_msg(plant_.state(), period, plant_.state().time_s, send_ns, state_msg_);
    set_timing(k > 0 ? latency_ns_[static_cast<std::size_t>(k - 1)] : -1, misses, wake_late_ns, state_msg_);
    slot_.store(slot_word(period, kOpen), std::memory_order_release);  // open before the state leaves
    state_writer_->write(&state_msg_);

    // Realtime: the active's answer until the deadline. Lockstep: the active's answer until the
    // failover timeout, then any standby's, until the watchdog; once the active has answered,
    // the live standbys (those that answered k - 1) get a short grace so they keep up.
    const std::int64_t active_deadline_ns = realtime ? release_ns + deadline_offset_ns : send_ns + failover_timeout_ns;
    const std::int64_t final_deadline_ns = realtime ? active_deadline_ns : send_ns + watchdog_ns;
    std::int64_t active_ready_ns = -1;
    for (;;) {
      const std::uint32_t seen = wake_.load(std::memory_order_acquire);
      const std::int64_t now = dds::monotonic_ns();
      const int active_index = candidate_index(active);
      std::int64_t wake_at = final_deadline_ns;
      if (answered(active_index, period)) {
        if (realtime) break;
        if (active_ready_ns < 0) active_ready_ns = now;
        bool all = true;
        const int count = candidate_count_.load(std::memory_order_acquire);
        for (int i = 0; i < count && all; ++i) {
          if (i == active_index) continue;
          const std::uint64_t word = candidates_[static_cast<std::size_t>(i)].word.load(std::memory_order_acquire);
          const bool live = (word >> 1) >= period;  // answered k - 1 (or k)
          if (live && !answered(i, period)) all = false;
        }
        if (all || now >= active_ready_ns + grace_ns) break;
        wake_at = active_ready_ns + grace_ns;
      } else if (now >= active_deadline_ns) {
        if (realtime) break;
        bool any = false;
        const int count = candidate_count_.load(std::memory_order_acquire);
        for (int i = 0; i < count && !any; ++i) any = answered(i, period) && eligible(i);
        if (any || now >= final_deadline_ns) break;
      } else {
        wake_at = active_deadline_ns;
      }
      if (!realtime && dds::stop_requested()) break;
      // Lockstep wakes every 100 ms to notice a stop request.
      dds::futex_wait_until(wake_, seen, realtime ? wake_at : std::min(wake_at, now + 100'000'000));
    }
    // Close the period: from here on the listener no longer writes a slot's answer to k that the
    // loop could read; answers to k arriving later only prove their controller alive.
    slot_.store(slot_word(period, kClosed), std::memory_order_release);
    const int active_index = candidate_index(active);
    int applied = -1;
    if (answered(active_index, period)) {
      applied = active_index;
    } else {
      const int count = candidate_count_.load(std::memory_order_acquire);
      for (int pass = 0; pass < 2 && applied < 0; ++pass) {
        for (int i = 0; i < count && applied < 0; ++i) {
          // The earliest registered standby that answered k and has followed the loop long enough
          // (a standby that just joined has unsettled filters and must not serve); demoted ones last.
          if (demoted_[static_cast<std::size_t>(i)] != (pass == 1)) continue;
          if (i != active_index && answered(i, period) && eligible(i)) applied = i;
        }
      }
    }
    const JointVector previous = held;
    if (applied >= 0) {
      const Candidate& candidate = candidates_[static_cast<std::size_t>(applied)];
      held = candidate.torque;
      latency_ns_[static_cast<std::size_t>(k)] = candidate.received_ns - send_ns;
      consecutive = 0;
      if (applied != active_index) {
        ++figures.served_by_standby;
        live_served_by_standby_.store(figures.served_by_standby, std::memory_order_relaxed);
      }
    } else if (realtime) {
      ++misses;  // hold the last command
      live_misses_.store(misses, std::memory_order_relaxed);
      figures.last_miss_period = k;
      if (++consecutive > figures.max_consecutive_misses) {
        figures.max_consecutive_misses = consecutive;
        figures.longest_gap_end = k;
      }
      if (swap_pending) ++swap_event.missed_periods;
    } else {
      figures.interrupted = dds::stop_requested();
      figures.controller_silent = !figures.interrupted;
      break;
    }
    if (swapped_now) swap_event.torque_step = (held - previous).cwiseAbs().maxCoeff();
    if (swap_pending && k + 1 >= swap_event.period + kSwapWindow) {
      record_event(swap_event);
      swap_pending = false;
    }
    // Failover: the active left failover_after periods in a row unanswered and a standby served.
    if (applied == active_index && applied >= 0) {
      active_silent = 0;
      last_active_period = k;
      first_served = -1;
      silent_misses = 0;
    } else {
      ++active_silent;
      if (applied < 0) {
        ++silent_misses;
      } else if (first_served < 0) {
        first_served = k;
        first_served_ns = candidates_[static_cast<std::size_t>(applied)].received_ns;
      }
      const std::uint64_t needed =
          applied >= 0 && demoted_[static_cast<std::size_t>(applied)] ? kDemotedFailoverFactor * failover_after
                                                                        : failover_after;
      if (active_silent >= needed && applied >= 0) {
        if (swap_pending) {
          record_event(swap_event);
          swap_pending = false;
        }
        ArbitrationEvent event;
        event.kind = EventKind::kFailover;
        event.period = k + 1;
        event.from = active;
        event.to = candidates_[static_cast<std::size_t>(applied)].id.load(std::memory_order_relaxed);
        event.torque_step = (held - previous).cwiseAbs().maxCoeff();
        event.last_from_period = last_active_period;
        event.first_served_period = first_served;
        event.missed_periods = silent_misses;
        const std::size_t first_unanswered = static_cast<std::size_t>(last_active_period + 1);
        event.takeover_ns = first_served_ns - state_send_ns_[first_unanswered];
        record_event(event);
        if (active_index >= 0) {
          const auto demoted = static_cast<std::size_t>(active_index);
          eligible_at_[demoted] = candidates_[demoted].answers.load(std::memory_order_relaxed) +
                                  static_cast<std::uint64_t>(options_.standby_eligible_after);
          demoted_[demoted] = true;
        }
        demoted_[static_cast<std::size_t>(applied)] = false;
        active = event.to;
        live_active_.store(active, std::memory_order_relaxed);
        publish_arbitration(active, event.from, period + 1, 2);
        active_silent = 0;
        last_active_period = k;
        first_served = -1;
        silent_misses = 0;
      }
    }
    plant_.step(held, period_s);
    figures.periods = period + 1;
    figures.sim_time_s = t + period_s;
    live_periods_.store(static_cast<std::int64_t>(figures.periods), std::memory_order_relaxed);
    if (plant_.diverged()) {
      // Safe stop: no further torque is applied; the run ends here and says so.
      figures.diverged = true;
      figures.diverged_at_s = t + period_s;
      figures.safe_stop = true;
      break;
    }
  }
  if (swap_pending) record_event(swap_event);
  figures.final_active_id = active;
  figures.promotion_requests = promotion_requests_.load();
  for (int i = 0; i < event_count_.load(); ++i) figures.events.push_back(events_[static_cast<std::size_t>(i)]);
  slot_.store(slot_word(static_cast<std::uint64_t>(periods_), kClosed), std::memory_order_release);

  figures.deadline_misses = misses;
  figures.plant_solver_fallbacks = static_cast<std::uint64_t>(plant_.fallback_steps());
  figures.rejected.non_finite = rejected_non_finite_.load();
  figures.rejected.stale = rejected_stale_.load();
  figures.rejected.unknown_controller = rejected_unknown_.load();
  figures.rejected.late = rejected_late_.load();
  figures.rejected.out_of_range = rejected_out_of_range_.load();
  std::vector<std::int64_t> latencies;
  latencies.reserve(static_cast<std::size_t>(figures.periods));
  for (std::uint64_t k = 0; k < figures.periods; ++k) {
    if (latency_ns_[k] >= 0) latencies.push_back(latency_ns_[k]);
  }
  figures.latency = summarize_latency(latencies);
  if (figures.longest_gap_end >= 0) {
    for (auto k = static_cast<std::uint64_t>(figures.longest_gap_end) + 1; k < figures.periods; ++k) {
      if (latency_ns_[k] >= 0) ++figures.answered_after_longest_gap;
    }
  }

  to_msg(figures, dds::monotonic_ns(), metrics_msg_);
  metrics_writer_->write(&metrics_msg_);
  // Let the monitor have every state and the final figures before the participant goes away.
  state_writer_->wait_for_acknowledgments(eprosima::fastrtps::Duration_t(3, 0));
  metrics_writer_->wait_for_acknowledgments(eprosima::fastrtps::Duration_t(3, 0));
  return figures;
}

}  // namespace scara::plant_node

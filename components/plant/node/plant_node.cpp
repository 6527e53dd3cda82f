#include "plant_node.hpp"

#include <algorithm>
#include <cmath>

#include <fastdds/dds/subscriber/SampleInfo.hpp>

#include "conversions.hpp"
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
  if (!(options_.deadline_fraction > 0.0 && options_.deadline_fraction < 1.0)) {
    throw std::invalid_argument("--deadline-fraction: must be in (0, 1)");
  }
  if (options_.accepted_controller_ids.empty()) options_.accepted_controller_ids = config_.accepted_controller_ids;
  periods_ = period_count(options_.duration_s, scenario_.control_period_s);
  state_send_ns_.assign(static_cast<std::size_t>(periods_), 0);
  latency_ns_.assign(static_cast<std::size_t>(periods_), -1);

  listener_ = std::make_unique<CommandListener>(*this);
  monitor_listener_ = std::make_unique<MonitorListener>(*this);
  participant_ = std::make_unique<dds::Participant>(config_, options_.domain, "scara_plant");
  Topic* state = participant_->topic(config_.state, TypeSupport(new msg::JointStatePubSubType()));
  Topic* command = participant_->topic(config_.command, TypeSupport(new msg::TorqueCommandPubSubType()));
  Topic* metrics = participant_->topic(config_.metrics, TypeSupport(new msg::MetricsPubSubType()));
  Topic* monitor = participant_->topic(config_.monitor_status, TypeSupport(new msg::MonitorStatusPubSubType()));
  command_reader_ = participant_->reader(command, config_.command.reader_profile, listener_.get());
  monitor_reader_ = participant_->reader(monitor, config_.monitor_status.reader_profile, monitor_listener_.get());
  state_writer_ = participant_->writer(state, config_.state.writer_profile);
  metrics_writer_ = participant_->writer(metrics, config_.metrics.writer_profile);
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

// Listener thread. Fast DDS calls one reader's listener from one thread at a time.
void PlantNode::on_command(const msg::TorqueCommand& command) noexcept {
  const std::int64_t received_ns = dds::monotonic_ns();
  if (!accepted_id(command.controller_id())) {
    rejected_unknown_.fetch_add(1, std::memory_order_relaxed);
    return;
  }
  if (!torque_is_finite(command)) {
    rejected_non_finite_.fetch_add(1, std::memory_order_relaxed);
    return;
  }
  const std::uint64_t slot = slot_.load(std::memory_order_acquire);
  const std::uint64_t open_period = slot >> 2;
  const std::uint64_t status = slot & 3U;
  if (command.state_seq() != open_period || status == kAnswered) {
    // latency_ns_ is written by this listener only: -1 marks a period that got no accepted answer.
    if (command.state_seq() < open_period && latency_ns_[static_cast<std::size_t>(command.state_seq())] < 0) {
      rejected_late_.fetch_add(1, std::memory_order_relaxed);  // the answer to a period that missed its deadline
    } else {
      rejected_stale_.fetch_add(1, std::memory_order_relaxed);  // old, duplicate or not yet published
    }
    return;
  }
  if (status == kClosed) {
    rejected_late_.fetch_add(1, std::memory_order_relaxed);
    return;
  }
  pending_torque_ = torque_of(command);
  std::uint64_t expected = slot;
  if (!slot_.compare_exchange_strong(expected, slot_word(open_period, kAnswered), std::memory_order_acq_rel)) {
    rejected_late_.fetch_add(1, std::memory_order_relaxed);  // the deadline closed it meanwhile
    return;
  }
  const auto k = static_cast<std::size_t>(open_period);
  if (k < latency_ns_.size()) latency_ns_[k] = received_ns - state_send_ns_[k];
  wake_.fetch_add(1, std::memory_order_release);
  dds::futex_wake_all(wake_);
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
  const bool realtime = options_.clock == ClockMode::kRealtime;

  plant_.reset(scenario_.initial_state);
  JointVector held = JointVector::Zero();
  std::uint64_t misses = 0;
  std::uint64_t consecutive = 0;
  const std::int64_t t0 = dds::monotonic_ns() + 2 * period_ns;
  const bool gate_on_monitor = options_.expect_metrics_readers > 0;
  const auto window = static_cast<std::uint64_t>(config_.lockstep_monitor_window);

  for (std::int64_t k = 0; k < periods_; ++k) {
    const std::int64_t release_ns = t0 + k * period_ns;
    if (realtime) dds::sleep_until_ns(release_ns);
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
    const double t = static_cast<double>(k) * period_s;
    const std::int64_t send_ns = dds::monotonic_ns();
    state_send_ns_[static_cast<std::size_t>(k)] = send_ns;
    to_msg(plant_.state(), period, plant_.state().time_s, send_ns, state_msg_);
    slot_.store(slot_word(period, kOpen), std::memory_order_release);  // open before the state leaves
    state_writer_->write(&state_msg_);

    const std::int64_t deadline_ns = realtime ? release_ns + deadline_offset_ns : send_ns + watchdog_ns;
    bool answered = false;
    for (;;) {
      const std::uint32_t seen = wake_.load(std::memory_order_acquire);
      std::uint64_t slot = slot_.load(std::memory_order_acquire);
      if ((slot & 3U) == kAnswered) {
        answered = true;
        break;
      }
      const std::int64_t now = dds::monotonic_ns();
      if (now >= deadline_ns || (!realtime && dds::stop_requested())) {
        if (slot_.compare_exchange_strong(slot, slot_word(period, kClosed), std::memory_order_acq_rel)) break;
        answered = (slot & 3U) == kAnswered;  // answered in the last instant
        break;
      }
      // Lockstep wakes every 100 ms to notice a stop request.
      dds::futex_wait_until(wake_, seen, realtime ? deadline_ns : std::min(deadline_ns, now + 100'000'000));
    }
    if (answered) {
      held = pending_torque_;
      consecutive = 0;
    } else if (realtime) {
      ++misses;  // hold the last command
      figures.last_miss_period = k;
      if (++consecutive > figures.max_consecutive_misses) {
        figures.max_consecutive_misses = consecutive;
        figures.longest_gap_end = k;
      }
    } else {
      figures.interrupted = dds::stop_requested();
      figures.controller_silent = !figures.interrupted;
      break;
    }
    plant_.step(held, period_s);
    figures.periods = period + 1;
    figures.sim_time_s = t + period_s;
    if (plant_.diverged()) {
      // Safe stop: no further torque is applied; the run ends here and says so.
      figures.diverged = true;
      figures.diverged_at_s = t + period_s;
      figures.safe_stop = true;
      break;
    }
  }
  slot_.store(slot_word(static_cast<std::uint64_t>(periods_), kClosed), std::memory_order_release);

  figures.deadline_misses = misses;
  figures.plant_solver_fallbacks = static_cast<std::uint64_t>(plant_.fallback_steps());
  figures.rejected.non_finite = rejected_non_finite_.load();
  figures.rejected.stale = rejected_stale_.load();
  figures.rejected.unknown_controller = rejected_unknown_.load();
  figures.rejected.late = rejected_late_.load();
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

#include "monitor_node.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <thread>

#include <fastdds/dds/subscriber/SampleInfo.hpp>

#include "conversions.hpp"
#include "scara/dds/clock.hpp"
#include "scara/dds/signals.hpp"
#include "scara_msgsPubSubTypes.h"

namespace scara::monitor_node {

using namespace eprosima::fastdds::dds;

template <typename Sample>
class MonitorNode::Listener : public DataReaderListener {
 public:
  explicit Listener(MonitorNode& node) : node_(node) {}
  void on_data_available(DataReader* reader) override {
    SampleInfo info;
    while (reader->take_next_sample(&sample_, &info) == ReturnCode_t::RETCODE_OK) {
      if (info.valid_data) node_.on_sample(sample_);
    }
  }

 private:
  MonitorNode& node_;
  Sample sample_;
};

MonitorNode::MonitorNode(const Scenario& scenario, const dds::DdsConfig& config, Options options)
    : scenario_(scenario), config_(config), options_(std::move(options)), period_s_(scenario.control_period_s) {
  rows_.reserve(static_cast<std::size_t>(std::llround(scenario_.duration_s / period_s_)) + 16);
  trace_ = std::make_unique<TraceWriter>(options_.out_dir + "/trace.csv");
  state_listener_ = std::make_unique<Listener<msg::JointState>>(*this);
  reference_listener_ = std::make_unique<Listener<msg::JointReference>>(*this);
  command_listener_ = std::make_unique<Listener<msg::TorqueCommand>>(*this);
  status_listener_ = std::make_unique<Listener<msg::ControllerStatus>>(*this);
  metrics_listener_ = std::make_unique<Listener<msg::Metrics>>(*this);
  participant_ = std::make_unique<dds::Participant>(config_, options_.domain, "scara_monitor");
  auto& p = *participant_;
  const std::string& deep = config_.monitor_reader_profile;
  p.reader(p.topic(config_.state, TypeSupport(new msg::JointStatePubSubType())), deep, state_listener_.get());
  p.reader(p.topic(config_.reference, TypeSupport(new msg::JointReferencePubSubType())), deep,
           reference_listener_.get());
  p.reader(p.topic(config_.command, TypeSupport(new msg::TorqueCommandPubSubType())), deep, command_listener_.get());
  p.reader(p.topic(config_.controller_status, TypeSupport(new msg::ControllerStatusPubSubType())),
           config_.controller_status.reader_profile, status_listener_.get());
  progress_writer_ = p.writer(p.topic(config_.monitor_status, TypeSupport(new msg::MonitorStatusPubSubType())),
                              config_.monitor_status.writer_profile);
  p.reader(p.topic(config_.metrics, TypeSupport(new msg::MetricsPubSubType())), config_.metrics.reader_profile,
           metrics_listener_.get());
}

MonitorNode::~MonitorNode() { participant_.reset(); }

MonitorNode::Row& MonitorNode::row_locked(std::uint64_t k) {
  if (k >= rows_.size()) rows_.resize(static_cast<std::size_t>(k) + 1);
  return rows_[static_cast<std::size_t>(k)];
}

void MonitorNode::on_sample(const msg::JointState& sample) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (sample.seq() < next_row_) return;
  Row& row = row_locked(sample.seq());
  if (row.has_state) ++duplicates_;
  row.has_state = true;
  row.position = position_of(sample);
}

void MonitorNode::on_sample(const msg::JointReference& sample) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (sample.seq() < next_row_) return;
  Row& row = row_locked(sample.seq());
  row.has_reference = true;
  row.desired = position_of(sample);
}

void MonitorNode::on_sample(const msg::TorqueCommand& sample) {
  // The same acceptance as the plant's (minus timing): a command from an unknown controller or
  // with a non-finite torque never appears in the trace; the first valid answer per state wins.
  const auto& ids = config_.accepted_controller_ids;
  if (std::find(ids.begin(), ids.end(), sample.controller_id()) == ids.end()) return;
  if (!torque_is_finite(sample)) return;
  std::lock_guard<std::mutex> lock(mutex_);
  ++commands_seen_;
  if (sample.state_seq() < next_row_) return;
  Row& row = row_locked(sample.state_seq());
  if (row.has_command) return;
  row.has_command = true;
  row.torque = torque_of(sample);
  row.adaptive_weight_norm = sample.adaptive_weight_norm();
  newest_command_state_ = std::max(newest_command_state_, static_cast<std::int64_t>(sample.state_seq()));
}

void MonitorNode::on_sample(const msg::ControllerStatus& sample) {
  std::lock_guard<std::mutex> lock(mutex_);
  status_ = sample;
}

void MonitorNode::on_sample(const msg::Metrics& sample) {
  if (!sample.final_report()) return;
  std::lock_guard<std::mutex> lock(mutex_);
  final_ = from_msg(sample);
}

void MonitorNode::drain_locked(bool force, std::uint64_t limit) {
  while (next_row_ < limit && next_row_ < rows_.size()) {
    Row& row = rows_[static_cast<std::size_t>(next_row_)];
    const bool answered = row.has_command || newest_command_state_ > static_cast<std::int64_t>(next_row_);
    if (!force && !(row.has_state && row.has_reference && answered)) return;
    if (row.has_command) {
      held_torque_ = row.torque;  // else: the plant held the previous command (deadline miss)
      last_weight_norm_ = row.adaptive_weight_norm;
    }
    if (!row.has_state && missing_state_++ == 0) first_missing_state_ = static_cast<std::int64_t>(next_row_);
    if (!row.has_reference) ++missing_reference_;
    if (row.has_state && row.has_reference) {
      const double t = static_cast<double>(next_row_) * period_s_;
      metrics_.add(row.position - row.desired, period_s_);
      trace_->write(t, row.position, row.desired, held_torque_);
    }
    ++next_row_;
  }
  if (force) {
    for (; next_row_ < limit; ++next_row_) {
      if (missing_state_++ == 0) first_missing_state_ = static_cast<std::int64_t>(next_row_);
      ++missing_reference_;
    }
  }
}

void MonitorNode::publish_progress_locked(bool always) {
  if (!always && next_row_ < progress_published_ + 32) return;
  progress_published_ = next_row_;
  progress_msg_.seq(progress_msg_.seq() + 1);
  progress_msg_.sim_time_s(static_cast<double>(next_row_) * period_s_);
  progress_msg_.send_time_ns(dds::monotonic_ns());
  progress_msg_.rows_recorded(next_row_);
  progress_writer_->write(&progress_msg_);
}

nlohmann::json MonitorNode::run() {
  std::optional<std::int64_t> final_seen_ns;
  std::uint64_t periods = 0;
  bool complete = false;
  for (;;) {
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
    std::lock_guard<std::mutex> lock(mutex_);
    drain_locked(false, final_ ? final_->periods : static_cast<std::uint64_t>(rows_.size()));
    publish_progress_locked(false);
    if (final_) {
      periods = final_->periods;
      if (!final_seen_ns) final_seen_ns = dds::monotonic_ns();
      if (next_row_ >= periods) {
        complete = true;
        break;
      }
      if (static_cast<double>(dds::monotonic_ns() - *final_seen_ns) > options_.final_timeout_s * 1e9) {
        drain_locked(true, periods);  // whatever never arrived is counted as lost
        complete = true;
        break;
      }
    }
    if (dds::stop_requested()) {
      periods = next_row_;
      break;
    }
  }
  std::lock_guard<std::mutex> lock(mutex_);
  trace_->flush();

  nlohmann::json report = make_report(options_.run, metrics_, static_cast<std::int64_t>(periods));
  const PlantFigures f = final_.value_or(PlantFigures{});
  report["complete"] = complete;
  report["diverged"] = f.diverged;
  if (f.diverged) report["diverged_at_s"] = f.diverged_at_s;
  report["safe_stop"] = f.safe_stop;
  report["plant_solver_fallbacks"] = f.plant_solver_fallbacks;
  report["adaptive_weight_norm"] = last_weight_norm_;
  report["deadline_misses"] = f.deadline_misses;
  report["deadline_miss_detail"] = {{"max_consecutive", f.max_consecutive_misses},
                                    {"last_period", f.last_miss_period},
                                    {"answered_after_longest_gap", f.answered_after_longest_gap}};
  report["lost_samples"] = missing_state_ + missing_reference_;
  report["lost_samples_detail"] = {{"state", missing_state_}, {"reference", missing_reference_},
                                   {"first_missing_state", first_missing_state_}};
  report["rejected_commands"] = {{"non_finite", f.rejected_non_finite},
                                 {"stale_or_duplicate", f.rejected_stale},
                                 {"unknown_controller", f.rejected_unknown_controller},
                                 {"late", f.rejected_late}};
  const auto us = [](std::int64_t ns) { return static_cast<double>(ns) / 1e3; };
  report["loop_latency_us"] = {{"p50", us(f.latency_ns[0])},  {"p90", us(f.latency_ns[1])},
                               {"p99", us(f.latency_ns[2])},  {"p999", us(f.latency_ns[3])},
                               {"max", us(f.latency_ns[4])}, {"samples", f.latency_samples}};
  if (status_) {
    report["controller_status"] = {{"id", status_->controller_id()},
                                   {"states_received", status_->states_received()},
                                   {"commands_sent", status_->commands_sent()},
                                   {"reference_waits", status_->reference_waits()}};
  }
  write_report(options_.out_dir + "/report.json", report);
  return report;
}

}  // namespace scara::monitor_node

#include "monitor_node.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <ctime>
#include <cstdio>
#include <fstream>
#include <thread>
#include <utility>

#include <spdlog/spdlog.h>

#include <fastdds/dds/subscriber/SampleInfo.hpp>

#include "conversions.hpp"
#include "scara/dds/run_figures_msg.hpp"
#include "scara/dds/clock.hpp"
#include "scara/dds/signals.hpp"
#include "scara/scenario/factory.hpp"
#include "scara_msgsPubSubTypes.h"

namespace scara::monitor_node {

using namespace eprosima::fastdds::dds;

namespace {
constexpr int kTraceRowsPerFlush = 100;

TimingMonitor::Config timing_config(const Scenario& scenario, const dds::DdsConfig& config, const Options& options) {
  TimingMonitor::Config c;
  c.period_ns = static_cast<std::int64_t>(std::llround(scenario.control_period_s * 1e9));
  c.late_after_ns = 2 * c.period_ns;  // an arrival more than two periods after the previous one
  c.realtime = options.run.clock == "realtime";
  c.reference_lookahead = config.reference_lookahead;
  return c;
}

nlohmann::json joints_json(const JointVector& v) {
  return nlohmann::json::array({v(0), v(1), v(2), v(3)});
}
}  // namespace

MonitorNode::MonitorNode(const Scenario& scenario, const dds::DdsConfig& config, Options options)
    : NodeBase(scenario, config, std::move(options)),
      period_s_(scenario.control_period_s),
      timing_(timing_config(scenario_, config_, options_)) {
  rows_.resize(kRowWindow);
  row_period_.assign(kRowWindow, 0);
  if (options_.resume) {
    // A restarted monitor: the killed one's complete rows stay, count in the metrics, and recording
    // goes on after the last of them.
    for (const TraceRow& row : read_trace(options_.out_dir + "/trace.csv")) {
      metrics_.add(row.q - row.qd, period_s_);
      effort_.add(row.tau, period_s_);
      held_torque_ = row.tau;
      resume_next_ = std::llround(row.t / period_s_) + 1;
      ++resumed_rows_;
    }
  }
  trace_ = std::make_unique<TraceWriter>(options_.out_dir + "/trace.csv", kTraceRowsPerFlush, options_.resume);
  pending_periods_.reserve(kTraceRowsPerFlush + 1);
  state_listener_ = std::make_unique<dds::TakeListener<msg::JointState, MonitorNode>>(*this);
  reference_listener_ = std::make_unique<dds::TakeListener<msg::JointReference, MonitorNode>>(*this);
  status_listener_ = std::make_unique<dds::TakeListener<msg::ControllerStatus, MonitorNode>>(*this);
  metrics_listener_ = std::make_unique<dds::TakeListener<msg::Metrics, MonitorNode>>(*this);
  arbitration_listener_ = std::make_unique<dds::TakeListener<msg::ArbitrationStatus, MonitorNode>>(*this);
  decision_listener_ = std::make_unique<dds::TakeListener<msg::LoopDecision, MonitorNode>>(*this);
  participant_ = std::make_unique<dds::Participant>(config_, options_.domain, "scara_monitor");
  auto& p = *participant_;
  // A watcher joins a running loop: it asks for no history (VOLATILE), so that the writers replay
  // nothing to it in the loop's threads; it says from which period its figures start.
  const std::string& deep = options_.watch ? config_.watch_reader_profile : config_.monitor_reader_profile;
  loop_readers_ = {
      // The observers' copy of state k, written once k closed: the monitor never wakes while a
      // controller computes k (docs/dds.md, "Observers off the critical path").
      p.reader(p.topic(config_.observed_state, TypeSupport(new msg::JointStatePubSubType())), deep,
               state_listener_.get()),
      p.reader(p.topic(config_.reference, TypeSupport(new msg::JointReferencePubSubType())), deep,
               reference_listener_.get()),
      p.reader(p.topic(config_.decision, TypeSupport(new msg::LoopDecisionPubSubType())), deep,
               decision_listener_.get())};
  reader_history_depth_ = loop_readers_[0]->get_qos().history().depth;
  writer_history_depth_ = p.writer_history_depth(config_.observed_state.writer_profile);  // the plant's, same XML
  p.reader(p.topic(config_.controller_status, TypeSupport(new msg::ControllerStatusPubSubType())),
           config_.controller_status.reader_profile, status_listener_.get());
  if (!options_.watch) {  // a watcher must not take part in the lockstep flow control
    progress_writer_ = p.writer(p.topic(config_.monitor_status, TypeSupport(new msg::MonitorStatusPubSubType())),
                                config_.monitor_status.writer_profile);
  }
  p.reader(p.topic(config_.arbitration, TypeSupport(new msg::ArbitrationStatusPubSubType())),
           config_.arbitration.reader_profile, arbitration_listener_.get());
  p.reader(p.topic(config_.metrics, TypeSupport(new msg::MetricsPubSubType())), config_.metrics.reader_profile,
           metrics_listener_.get());
}

void MonitorNode::on_sample(const msg::ArbitrationStatus& sample) {
  std::lock_guard<std::mutex> lock(mutex_);
  arbitration_.emplace_back(sample.since_period(), sample.active_controller_id());
  std::sort(arbitration_.begin(), arbitration_.end());
}

std::int32_t MonitorNode::active_for_locked(std::uint64_t k) const {
  if (recorded_active_ >= 0) return recorded_active_;
  std::int32_t active = config_.accepted_controller_ids.front();
  for (const auto& [since, id] : arbitration_) {
    if (since <= k) active = id;
  }
  return active;
}

void MonitorNode::write_live_locked() {
  const std::int64_t now = dds::monotonic_ns();
  if (now - last_live_ns_ < 250'000'000) return;
  last_live_ns_ = now;
  const nlohmann::json live = {{"rows", next_row_},
                               {"sim_time_s", static_cast<double>(next_row_) * period_s_},
                               {"tracking_error_max", last_error_},
                               {"active_controller", active_for_locked(next_row_ > 0 ? next_row_ - 1 : 0)}};
  try {
    write_file_atomically(options_.out_dir + "/live_monitor.json", live.dump() + "\n", "live status");
  } catch (const std::exception& error) {
    // The monitor keeps recording without its live file; said once, not four times a second.
    if (!live_write_failed_) spdlog::warn("scara_monitor: {} (recording goes on; later failures are not logged)", error.what());
    live_write_failed_ = true;
  }
}

MonitorNode::~MonitorNode() { participant_.reset(); }

MonitorNode::Row& MonitorNode::row_locked(std::uint64_t k) {
  if (k < next_row_) {  // a late sample for a period already written: nothing can use it
    discarded_row_ = Row{};
    return discarded_row_;
  }
  if (k >= next_row_ + kRowWindow) drain_locked(true, k + 1 - kRowWindow);  // make room: the oldest are lost
  rows_seen_ = std::max(rows_seen_, k + 1);
  const auto slot = static_cast<std::size_t>(k % kRowWindow);
  if (row_period_[slot] != k + 1) {
    rows_[slot] = Row{};
    row_period_[slot] = k + 1;
  }
  return rows_[slot];
}

void MonitorNode::on_sample(const msg::JointState& sample) {
  const std::int64_t arrival_ns = dds::monotonic_ns();
  std::lock_guard<std::mutex> lock(mutex_);
  timing_.on_state(sample.seq(), arrival_ns, sample.send_time_ns(), sample.previous_latency_ns(),
                   sample.deadline_misses(), sample.wake_late_ns());
  if (first_state_seq_ < 0) {
    first_state_seq_ = static_cast<std::int64_t>(sample.seq());
    listening_since_ns_ = arrival_ns;
  }
  // The monitor's lag: how old this state is as it takes it, for states sent while it listened.
  // A lockstep re-send of a state already here (loop/lockstep_resend.hpp) carries the first
  // write's stamp: it says nothing of the lag.
  if (sample.send_time_ns() >= listening_since_ns_ && static_cast<std::int64_t>(sample.seq()) > newest_state_seq_) {
    ledger_.on_state_taken(static_cast<double>(arrival_ns - sample.send_time_ns()) / (period_s_ * 1e9));
  }
  last_state_arrival_ns_ = arrival_ns;
  newest_state_seq_ = std::max(newest_state_seq_, static_cast<std::int64_t>(sample.seq()));
  if (sample.seq() < next_row_) return;
  Row& row = row_locked(sample.seq());
  row.has_state = true;
  row.position = position_of(sample);
}

void MonitorNode::on_sample(const msg::JointReference& sample) {
  const std::int64_t arrival_ns = dds::monotonic_ns();
  std::lock_guard<std::mutex> lock(mutex_);
  timing_.on_reference(sample.seq(), arrival_ns);
  if (first_reference_seq_ < 0) first_reference_seq_ = static_cast<std::int64_t>(sample.seq());
  newest_reference_seq_ = std::max(newest_reference_seq_, static_cast<std::int64_t>(sample.seq()));
  if (sample.seq() < next_row_) return;
  Row& row = row_locked(sample.seq());
  row.has_reference = true;
  row.desired = position_of(sample);
}

void MonitorNode::on_sample(const msg::LoopDecision& sample) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (static_cast<std::int64_t>(sample.seq()) > newest_decision_seq_) {
    newest_decision_seq_ = static_cast<std::int64_t>(sample.seq());
    active_controller_id_ = sample.active_controller_id();  // the live view's, before any row
  }
  if (sample.seq() < next_row_) return;
  Row& row = row_locked(sample.seq());
  row.has_decision = true;
  row.applied_id = sample.controller_id();
  row.active_id = sample.active_controller_id();
  row.adaptive_weight_norm = sample.adaptive_weight_norm();
  for (int j = 0; j < kJointCount; ++j) row.applied(j) = sample.torque()[j];
}

void MonitorNode::on_sample(const msg::ControllerStatus& sample) {
  std::lock_guard<std::mutex> lock(mutex_);
  status_ = sample;
}

void MonitorNode::on_sample(const msg::Metrics& sample) {
  if (!sample.final_report()) return;
  std::lock_guard<std::mutex> lock(mutex_);
  final_ = dds::from_msg(sample);
}

void MonitorNode::start_locked() {
  // The first period: the oldest one both the state and the reference writer still hold (0 for a
  // monitor present from the start), or after the rows of a resumed trace.
  if (started_ || first_state_seq_ < 0 || first_reference_seq_ < 0) return;
  started_ = true;
  next_row_ = static_cast<std::uint64_t>(std::max({first_state_seq_, first_reference_seq_, resume_next_}));
  recording_from_ = static_cast<std::int64_t>(next_row_);
  progress_published_ = next_row_;
  if (next_row_ > 0 || resumed_rows_ > 0) {
    spdlog::info("scara_monitor: joined late: first state received is period {} (t = {:.3f} s); figures start at "
                 "period {} (t = {:.3f} s){}",
                 first_state_seq_, static_cast<double>(first_state_seq_) * period_s_, next_row_,
                 static_cast<double>(next_row_) * period_s_,
                 resumed_rows_ > 0 ? fmt::format("; {} rows kept from the earlier trace", resumed_rows_) : "");
  }
}

void MonitorNode::drain_locked(bool force, std::uint64_t limit) {
  start_locked();
  if (!started_ && !force) return;
  while (next_row_ < limit && next_row_ < rows_seen_) {
    Row& row = row_locked(next_row_);
    // A sample missing while a later one of the same topic has arrived is lost for good (reliable,
    // in order: the writer no longer held it): count it and go on, never wait for it. Waiting
    // here kept the trace at the first lost row until the end of the run (issue 13, --secure).
    const auto k = static_cast<std::int64_t>(next_row_);
    const bool state_settled = row.has_state || newest_state_seq_ > k;
    const bool reference_settled = row.has_reference || newest_reference_seq_ > k;
    const bool decision_settled = row.has_decision || newest_decision_seq_ > k;
    if (!force && !(state_settled && reference_settled && decision_settled)) return;
    if (row.has_decision) {
      held_torque_ = row.applied;  // the plant's word for what it applied in this period
      recorded_active_ = row.active_id;
      if (row.applied_id >= 0) last_weight_norm_ = row.adaptive_weight_norm;  // the applied answer's
    }  // a lost decision: the trace repeats the previous torque for it
    ledger_.settle(next_row_, row.has_state, row.has_reference, row.has_decision);
    if (row.has_state && row.has_reference) {
      metrics_.add(row.position - row.desired, period_s_);
      effort_.add(held_torque_, period_s_);  // the trace row's torque
      current_error_ = (row.position - row.desired).cwiseAbs();
      ++rows_written_;
      last_error_ = (row.position - row.desired).cwiseAbs().maxCoeff();
      write_trace_row_locked(next_row_, row);
    }
    ++next_row_;
  }
  if (force) {
    for (; next_row_ < limit; ++next_row_) ledger_.settle(next_row_, false, false, false);  // never seen
  }
}

void MonitorNode::write_trace_row_locked(std::uint64_t period, const Row& row) {
  if (trace_->failed()) {
    ++trace_rows_not_written_;
    return;
  }
  if (trace_->rows_pending() == 0) pending_periods_.clear();
  pending_periods_.push_back(period);
  try {
    trace_->write(static_cast<double>(period) * period_s_, row.position, row.desired, held_torque_);
  } catch (const std::exception& error) {
    record_trace_failure_locked(error);
    return;
  }
  if (trace_->rows_pending() == 0) pending_periods_.clear();
}

void MonitorNode::record_trace_failure_locked(const std::exception& error) {
  // The rows handed to the writer that did not reach the file whole (it was cut back to its last
  // complete row) are the tail of pending_periods_: the first of them is where the trace ends.
  const auto lost = static_cast<std::size_t>(trace_->rows_pending());
  const std::size_t first = pending_periods_.size() > lost ? pending_periods_.size() - lost : 0;
  trace_first_missing_period_ = first < pending_periods_.size() ? static_cast<std::int64_t>(pending_periods_[first])
                                                                : static_cast<std::int64_t>(next_row_);
  trace_rows_not_written_ += lost;
  trace_error_ = error.what();
  output_failed_ = true;
  spdlog::error("scara_monitor: {} (from period {}, t = {:.3f} s, on): trace.csv ends at period {} after {} rows; "
                "the monitor goes on recording the metrics and the report, and will exit non-zero",
                trace_error_, trace_first_missing_period_,
                static_cast<double>(trace_first_missing_period_) * period_s_, trace_first_missing_period_ - 1,
                resumed_rows_ + static_cast<std::uint64_t>(trace_->rows_on_disk()));
}

bool MonitorNode::loop_readers_matched() const {
  for (DataReader* reader : loop_readers_) {
    if (dds::matched_writers(reader) < 1) return false;
  }
  return true;
}

void MonitorNode::publish_progress_locked(bool always) {
  if (progress_writer_ == nullptr) return;  // --watch
  if (!always && next_row_ < progress_published_ + 32) return;
  progress_published_ = next_row_;
  progress_msg_.seq(progress_msg_.seq() + 1);
  progress_msg_.sim_time_s(static_cast<double>(next_row_) * period_s_);
  progress_msg_.send_time_ns(dds::monotonic_ns());
  progress_msg_.rows_recorded(next_row_);
  progress_writer_->write(&progress_msg_);
}

nlohmann::json MonitorNode::status_locked(const char* state) const {
  const auto& tl = timing_.timeline();
  const std::uint64_t period = next_row_ > 0 ? next_row_ - 1 : 0;
  return {{"schema", 1},
          {"state", state},
          {"mode", options_.watch ? "watch" : (options_.resume ? "resume" : "run")},
          {"domain", options_.domain},
          {"updated_unix_s", static_cast<double>(std::time(nullptr))},
          {"updated_mono_ns", dds::monotonic_ns()},
          {"joined_at_period", first_state_seq_},
          {"first_period", recording_from_},
          {"rows_recorded", next_row_},
          {"period", rows_written_ > 0 ? static_cast<std::int64_t>(period) : -1},
          {"sim_time_s", rows_written_ > 0 ? static_cast<double>(period) * period_s_ : 0.0},
          {"periods_total", final_ ? static_cast<std::int64_t>(final_->periods)
                                   : static_cast<std::int64_t>(std::llround(scenario_.duration_s / period_s_))},
          {"active_controller_id", rows_written_ > 0 ? active_for_locked(period) : active_controller_id_},
          {"deadline_misses", {{"plant", timing_.plant_misses_seen()},
                               {"state_late", tl.count(MissSource::kStateLate)},
                               {"state_gap", tl.count(MissSource::kStateGap)},
                               {"reference_late", tl.count(MissSource::kReferenceLate)},
                               {"reference_gap", tl.count(MissSource::kReferenceGap)}}},
          {"tracking_error", joints_json(current_error_)},
          {"mape", joints_json(metrics_.mape())},
          {"iae", joints_json(metrics_.iae())},
          {"iae_mean", joints_json(metrics_.iae_mean())},
          {"adaptive_weight_norm", last_weight_norm_},
          {"latency_us", {{"p50", static_cast<double>(timing_.latency().percentile_ns(0.5)) / 1e3},
                          {"p99", static_cast<double>(timing_.latency().percentile_ns(0.99)) / 1e3},
                          {"max", static_cast<double>(timing_.latency().max_ns()) / 1e3}}}};
}

void MonitorNode::write_status_locked(const char* state, bool log) {
  const nlohmann::json status = status_locked(state);
  try {
    write_file_atomically(options_.out_dir + "/status.json", status.dump() + "\n");
    status_warned_ = false;
  } catch (const std::exception& error) {
    if (!status_warned_) spdlog::warn("scara_monitor: {} (the live view is stale until it can be written)", error.what());
    status_warned_ = true;  // once per failure spell, not every second
  }
  if (!log) return;
  if (rows_written_ == 0) {
    spdlog::info("scara_monitor: {}: no period recorded yet", state);
    return;
  }
  const auto& m = status["deadline_misses"];
  spdlog::info("scara_monitor: t {:.3f} s period {}/{} ctrl {} | misses plant {} state late {} gap {} | "
               "|e| {:.2e} {:.2e} {:.2e} {:.2e} | IAE/T {:.2e} {:.2e} {:.2e} {:.2e} | latency p99 {:.0f} us",
               status["sim_time_s"].get<double>(), status["period"].get<std::int64_t>(),
               status["periods_total"].get<std::int64_t>(), status["active_controller_id"].get<std::int32_t>(), m["plant"].get<std::uint64_t>(),
               m["state_late"].get<std::uint64_t>(), m["state_gap"].get<std::uint64_t>(), current_error_(0),
               current_error_(1), current_error_(2), current_error_(3), metrics_.iae_mean()(0), metrics_.iae_mean()(1),
               metrics_.iae_mean()(2), metrics_.iae_mean()(3), status["latency_us"]["p99"].get<double>());
}

// Records rows until the plant's final figures say the run is over (or the watch ends, or a stop).
MonitorNode::Recording MonitorNode::record() {
  Recording r;
  std::optional<std::int64_t> final_seen_ns;
  bool loop_started = false;      // a copy of started_, read outside the lock
  std::int64_t next_ready_ns = 0;  // when to say "ready" again
  for (;;) {
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
    // Ready: every loop reader has matched its writer on this side too. Only then does the plant
    // start (it waits for a MonitorStatus): a reader the plant's writer had matched but that had
    // not yet matched the writer itself missed the first periods for good (Fast DDS 2.9.1 data
    // sharing gives such a late joiner no history; seen beside stress-ng: 76 states). Said again
    // every 100 ms until the first state arrives, for the same reason on the plant's side (its
    // status reader may join after the first one). Asked outside mutex_: the listeners take it
    // inside Fast DDS's callbacks.
    const std::int64_t now_ns = dds::monotonic_ns();
    const bool ready_now = !loop_started && progress_writer_ != nullptr && now_ns >= next_ready_ns &&
                           loop_readers_matched();
    if (ready_now) next_ready_ns = now_ns + 100'000'000;
    std::lock_guard<std::mutex> lock(mutex_);
    if (ready_now) publish_progress_locked(true);
    loop_started = started_;
    drain_locked(false, final_ ? final_->periods : rows_seen_);
    publish_progress_locked(false);
    if (const std::int64_t now = dds::monotonic_ns();
        now - last_status_ns_ >= static_cast<std::int64_t>(options_.status_every_s * 1e9)) {
      last_status_ns_ = now;
      write_status_locked(final_ ? "finishing" : (started_ ? "running" : "waiting"), true);
    }
    write_live_locked();
    if (final_) {
      r.periods = final_->periods;
      if (!final_seen_ns) final_seen_ns = dds::monotonic_ns();
      if (next_row_ >= r.periods) {
        r.complete = true;
        break;
      }
      if (static_cast<double>(dds::monotonic_ns() - *final_seen_ns) > options_.final_timeout_s * 1e9) {
        drain_locked(true, r.periods);  // whatever never arrived is counted as lost
        r.complete = true;
        break;
      }
    }
    if (options_.watch && started_ && !final_ &&
        static_cast<double>(dds::monotonic_ns() - last_state_arrival_ns_) > options_.final_timeout_s * 1e9) {
      spdlog::warn("scara_monitor: no state for {} s: the deployment has gone; ending the watch", options_.final_timeout_s);
      drain_locked(false, rows_seen_);
      r.periods = next_row_;
      break;
    }
    if (dds::stop_requested()) {
      r.periods = next_row_;
      break;
    }
  }
  return r;
}

nlohmann::json MonitorNode::wait_for_launch_record() const {
  if (options_.launch_record.empty()) return nullptr;
  const std::int64_t give_up_ns = dds::monotonic_ns() + static_cast<std::int64_t>(options_.launch_record_timeout_s * 1e9);
  for (;;) {
    nlohmann::json record = read_json_file(options_.launch_record);  // written atomically: whole or not there
    if (!record.is_null()) return record;
    if (dds::stop_requested() || dds::monotonic_ns() > give_up_ns) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  spdlog::warn("scara_monitor: no launcher's record in {} ({}): report.json has no \"processes\" and no controller kinds",
               options_.launch_record, dds::stop_requested() ? "stopped first" : "timed out");
  return nullptr;
}

nlohmann::json MonitorNode::run() {
  const Recording recording = record();
  const nlohmann::json launch = wait_for_launch_record();
  std::lock_guard<std::mutex> lock(mutex_);
  if (!trace_->failed()) {
    try {
      trace_->flush();
    } catch (const std::exception& error) {
      record_trace_failure_locked(error);
    }
  }
  if (final_) timing_.finish(final_->periods, final_->decisions.misses);
  if (!final_ && !options_.watch) {
    spdlog::error("scara_monitor: stopped before the plant's final report arrived (plant killed or gone?): "
                  "report.json has the {} periods this monitor recorded; the plant's figures (deadline_misses, "
                  "rejected_commands, loop_latency_us, ...) are missing and null in the report", next_row_);
  }

  nlohmann::json report = report_locked(recording, kinds_of(launch));
  add_launch_record(report, launch);
  write_outputs_locked(report);
  write_status_locked("done", false);
  return report;
}

// The plant's figures, from its final Metrics (null without them), and what this monitor lost.
void MonitorNode::add_plant_figures(nlohmann::json& report, const ControllerKinds& kinds) const {
  add_run_figures(report, final_ ? &*final_ : nullptr, period_s_, kinds, "the plant's final Metrics (DDS)");
  report["adaptive_weight_norm"] = last_weight_norm_;
  add_losses(report, ledger_, reader_history_depth_, writer_history_depth_);
}

// What this monitor recorded of the run: the trace, the periods it covered and what it lost.
void MonitorNode::add_coverage_locked(std::uint64_t periods, nlohmann::json& report) const {
  const std::uint64_t recorded = resumed_rows_ + static_cast<std::uint64_t>(trace_->rows_on_disk());
  report["trace"] = {{"complete", !trace_->failed()},
                     {"rows", recorded},
                     {"error", trace_->failed() ? nlohmann::json(trace_error_) : nlohmann::json(nullptr)},
                     {"first_missing_period", trace_first_missing_period_},
                     {"rows_not_written", trace_rows_not_written_}};
  report["coverage"] = {{"mode", options_.watch ? "watch" : (options_.resume ? "resume" : "run")},
                        {"joined_at_period", first_state_seq_},
                        {"first_period", recording_from_},
                        {"resumed_rows", resumed_rows_},
                        {"rows_recorded", rows_written_},
                        {"trace_rows", recorded},
                        {"not_in_trace", periods > recorded ? periods - recorded : 0},
                        {"metrics_periods", metrics_.samples()}};
  const std::int64_t gap = recording_from_ > resume_next_ ? recording_from_ - resume_next_ : 0;
  report["monitor_lost"] = {{"before_join", gap},
                            {"gap_periods", gap > 0 ? nlohmann::json::array({resume_next_, recording_from_ - 1})
                                                    : nlohmann::json(nullptr)},
                            {"state_gaps", timing_.states().missing()},
                            {"reference_gaps", timing_.references().missing()}};
}

nlohmann::json MonitorNode::report_locked(const Recording& recording, const ControllerKinds& kinds) {
  const std::uint64_t periods = recording.periods;
  const bool complete = recording.complete;
  nlohmann::json report = make_report(options_.run, metrics_, effort_, static_cast<std::int64_t>(periods));
  // Complete: this monitor (with the rows it resumed) saw every period from 0 on.
  // ... and none of them was lost (a gap the straggler timeout gave up on is not "complete").
  report["complete"] = complete && recording_from_ == resume_next_ && !trace_->failed() &&
                       !ledger_.overloaded();
  report["plant_final_report"] = final_.has_value();
  add_plant_figures(report, kinds);
  if (status_) {
    report["controller_status"] = {{"id", status_->controller_id()},
                                   {"states_received", status_->states_received()},
                                   {"commands_sent", status_->commands_sent()},
                                   {"reference_waits", status_->reference_waits()}};
  }
  const nlohmann::json timing = timing_report(timing_);
  for (const auto& [key, value] : timing.items()) report[key] = value;
  add_coverage_locked(periods, report);
  return report;
}

// Each CSV on its own: one that cannot be written does not keep the other or the report out.
void MonitorNode::write_outputs_locked(const nlohmann::json& report) {
  try {
    write_histogram_csv(options_.out_dir + "/latency_histogram.csv", timing_.latency());
  } catch (const std::exception& error) {
    output_failed_ = true;
    spdlog::error("scara_monitor: {}", error.what());
  }
  try {
    write_misses_csv(options_.out_dir + "/deadline_misses.csv", timing_.timeline());
  } catch (const std::exception& error) {
    output_failed_ = true;
    spdlog::error("scara_monitor: {}", error.what());
  }
  try {
    write_report(options_.out_dir + "/report.json", report);
  } catch (const std::exception& error) {
    output_failed_ = true;
    if (options_.fallback_dir.empty()) throw;
    spdlog::error("scara_monitor: {}; writing it to {} instead", error.what(), options_.fallback_dir);
    write_report(options_.fallback_dir + "/report.json", report);  // throws naming that path
    spdlog::info("scara_monitor: wrote {}/report.json", options_.fallback_dir);
  }
}

}  // namespace scara::monitor_node

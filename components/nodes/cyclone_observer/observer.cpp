#include "observer.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <thread>

#include "scara/controller/control_laws.hpp"
#include "scara/dds/clock.hpp"
#include "scara/dds/signals.hpp"

namespace scara::cyclone_observer {

namespace {
// Topics every run has (every_topic_seen requires a sample of each).
constexpr const char* kTopics[] = {"state", "reference", "command", "controller_status", "metrics", "monitor_status"
#ifdef SCARA_HAVE_ARBITRATION
                                   , "arbitration"
#endif
};
#ifdef SCARA_HAVE_ARBITRATION
// Topics only some runs have (a hot swap): reported, not required.
constexpr const char* kOptionalTopics[] = {"promotion"};
#endif
}

template <typename Sample>
void Observer::available(dds_entity_t reader, void* self) {
  auto* observer = static_cast<Observer*>(self);
  Sample sample{};
  void* samples[1] = {&sample};
  dds_sample_info_t info{};
  while (dds_take(reader, samples, &info, 1, 1) > 0) {
    if (info.valid_data) observer->on_sample(sample, info.publication_handle);
  }
}

Observer::Observer(const dds::DdsConfig& config, const cyclone::QosProfiles& profiles, Options options)
    : config_(config), options_(options) {
  // The same readers as the Fast DDS monitor: the deep monitor profile for the loop topics.
  const cyclone::EndpointQos& deep = profiles.reader(config_.monitor_reader_profile);
  const cyclone::EndpointQos& status_qos = profiles.reader(config_.controller_status.reader_profile);
  const cyclone::EndpointQos& metrics_qos = profiles.reader(config_.metrics.reader_profile);
  participant_ = std::make_unique<cyclone::Participant>(options_.domain, "scara_cyclone_observer");
  auto& p = *participant_;
  state_topic_ = p.topic(config_.state, &scara_msg_JointState_desc);
  state_qos_ = deep;
  p.reader(p.topic(config_.reference, &scara_msg_JointReference_desc), deep, &available<scara_msg_JointReference>,
           this, "reference");
  p.reader(p.topic(config_.command, &scara_msg_TorqueCommand_desc), deep, &available<scara_msg_TorqueCommand>, this,
           "command");
  p.reader(p.topic(config_.controller_status, &scara_msg_ControllerStatus_desc), status_qos,
           &available<scara_msg_ControllerStatus>, this, "controller status");
  metrics_reader_ = p.reader(p.topic(config_.metrics, &scara_msg_Metrics_desc), metrics_qos,
                             &available<scara_msg_Metrics>, this, "metrics");
  p.reader(p.topic(config_.monitor_status, &scara_msg_MonitorStatus_desc),
           profiles.reader(config_.monitor_status.reader_profile), &available<scara_msg_MonitorStatus>, this,
           "monitor status");
#ifdef SCARA_HAVE_ARBITRATION
  p.reader(p.topic(config_.promotion, &scara_msg_PromotionRequest_desc), profiles.reader(config_.promotion.reader_profile),
           &available<scara_msg_PromotionRequest>, this, "promotion");
  p.reader(p.topic(config_.arbitration, &scara_msg_ArbitrationStatus_desc),
           profiles.reader(config_.arbitration.reader_profile), &available<scara_msg_ArbitrationStatus>, this,
           "arbitration");
#endif
}

Observer::~Observer() { participant_.reset(); }

bool Observer::subscribe_to_state(double timeout_s) {
  // Cyclone learns the plant's writers from its discovery data in the order the plant created
  // them (the state writer before the metrics writer): once the metrics reader has matched here,
  // the state writer is known, and a state reader created now accepts the plant's samples from
  // the first. The plant's own match of that reader (it waits for it before period 0) can come
  // earlier than Cyclone's; a reader created at once could then miss the start of a fast
  // lockstep run and get only the writer's history (seen: the last 256 of 2000 states).
  const std::int64_t give_up = dds::monotonic_ns() + static_cast<std::int64_t>(timeout_s * 1e9);
  bool matched = false;
  while (!(matched = cyclone::matched_writers(metrics_reader_) > 0) && dds::monotonic_ns() < give_up &&
         !dds::stop_requested()) {
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  participant_->reader(state_topic_, state_qos_, &available<scara_msg_JointState>, this, "state");
  return matched;
}

StreamStats& Observer::stream_locked(const std::string& topic, dds_instance_handle_t writer) {
  auto& writers = streams_[topic];
  auto it = writers.find(writer);
  if (it == writers.end()) {
    it = writers.emplace(writer, StreamStats{}).first;
    writer_order_[topic].push_back(writer);
  }
  return it->second;
}

void Observer::problem_locked(StreamStats& stream, bool non_finite, const std::string& text) {
  if (non_finite) {
    ++stream.non_finite;
  } else {
    ++stream.implausible;
  }
  ++problems_total_;
  if (problems_.size() < options_.max_problems) problems_.push_back(text);
}

void Observer::sequence_locked(StreamStats& stream, const std::string& topic, std::uint64_t seq) {
  const auto s = static_cast<std::int64_t>(seq);
  if (topic == "state" && s == stream.last_seq) {
    // The lockstep plant writes state k again while an expected answer to k is missing
    // (loop::LockstepResend: 10, 30, 70 ... ms after the first write): a re-send, not a problem.
    ++stream.repeats;
    return;
  }
  ++stream.samples;
  if (stream.first_seq < 0) {
    stream.first_seq = s;
  } else if (s == stream.last_seq + 1) {
    // in order
  } else if (s > stream.last_seq + 1) {
    stream.gaps += static_cast<std::uint64_t>(s - stream.last_seq - 1);
    ++problems_total_;
    if (problems_.size() < options_.max_problems) {
      problems_.push_back(topic + ": gap: seq " + std::to_string(stream.last_seq) + " then " + std::to_string(s));
    }
  } else {
    ++stream.out_of_order;
    ++problems_total_;
    if (problems_.size() < options_.max_problems) {
      problems_.push_back(topic + ": out of order: seq " + std::to_string(s) + " after " +
                          std::to_string(stream.last_seq));
    }
    return;  // keep last_seq at the newest
  }
  stream.last_seq = s;
}

void Observer::send_time_locked(StreamStats& stream, const std::string& topic, std::int64_t send_ns,
                                std::uint64_t seq) {
  if (send_ns <= 0 || send_ns < stream.last_send_ns) {
    problem_locked(stream, false, topic + " seq " + std::to_string(seq) + ": send_time_ns " + std::to_string(send_ns) +
                                      " not positive or earlier than the writer's previous " +
                                      std::to_string(stream.last_send_ns));
  }
  stream.last_send_ns = std::max(stream.last_send_ns, send_ns);
}

void Observer::values_locked(StreamStats& stream, const std::string& topic, std::uint64_t seq, const double* values,
                             std::size_t count, const char* field) {
  for (std::size_t i = 0; i < count; ++i) {
    if (!std::isfinite(values[i])) {
      problem_locked(stream, true, topic + " seq " + std::to_string(seq) + ": " + field + "[" + std::to_string(i) +
                                       "] is not finite");
      return;
    }
    if (std::fabs(values[i]) > options_.max_abs) {
      problem_locked(stream, false, topic + " seq " + std::to_string(seq) + ": |" + field + "[" + std::to_string(i) +
                                        "]| = " + std::to_string(std::fabs(values[i])) + " exceeds --max-abs " +
                                        std::to_string(options_.max_abs));
      return;
    }
  }
}

void Observer::sim_time_locked(StreamStats& stream, const std::string& topic, std::uint64_t seq, double sim_time_s,
                               std::uint64_t period) {
  if (!std::isfinite(sim_time_s)) {
    problem_locked(stream, true, topic + " seq " + std::to_string(seq) + ": sim_time_s is not finite");
    return;
  }
  if (options_.period_s <= 0.0) return;
  const double expected = static_cast<double>(period) * options_.period_s;
  if (std::fabs(sim_time_s - expected) > 1e-9 * std::max(1.0, expected)) {
    problem_locked(stream, false, topic + " seq " + std::to_string(seq) + ": sim_time_s " + std::to_string(sim_time_s) +
                                      " != period " + std::to_string(period) + " x T = " + std::to_string(expected));
  }
}

void Observer::on_sample(const scara_msg_JointState& s, dds_instance_handle_t writer) {
  std::lock_guard<std::mutex> lock(mutex_);
  StreamStats& stream = stream_locked("state", writer);
  sequence_locked(stream, "state", s.seq);
  send_time_locked(stream, "state", s.send_time_ns, s.seq);
  sim_time_locked(stream, "state", s.seq, s.sim_time_s, s.seq);
  values_locked(stream, "state", s.seq, s.position, 4, "position");
  values_locked(stream, "state", s.seq, s.velocity, 4, "velocity");
}

void Observer::on_sample(const scara_msg_JointReference& s, dds_instance_handle_t writer) {
  std::lock_guard<std::mutex> lock(mutex_);
  StreamStats& stream = stream_locked("reference", writer);
  sequence_locked(stream, "reference", s.seq);
  send_time_locked(stream, "reference", s.send_time_ns, s.seq);
  sim_time_locked(stream, "reference", s.seq, s.sim_time_s, s.seq);
  values_locked(stream, "reference", s.seq, s.position, 4, "position");
  values_locked(stream, "reference", s.seq, s.velocity, 4, "velocity");
  values_locked(stream, "reference", s.seq, s.acceleration, 4, "acceleration");
}

void Observer::on_sample(const scara_msg_TorqueCommand& s, dds_instance_handle_t writer) {
  std::lock_guard<std::mutex> lock(mutex_);
  StreamStats& stream = stream_locked("command", writer);
  sequence_locked(stream, "command", s.seq);
  send_time_locked(stream, "command", s.send_time_ns, s.seq);
  sim_time_locked(stream, "command", s.seq, s.sim_time_s, s.state_seq);
  values_locked(stream, "command", s.seq, s.torque, 4, "torque");
  if (!std::isfinite(s.adaptive_weight_norm) || s.adaptive_weight_norm < 0.0) {
    problem_locked(stream, !std::isfinite(s.adaptive_weight_norm),
                   "command seq " + std::to_string(s.seq) + ": adaptive_weight_norm not finite and >= 0");
  }
  const auto state = static_cast<std::int64_t>(s.state_seq);
  if (stream.last_state_seq >= 0 && state <= stream.last_state_seq) {
    problem_locked(stream, false, "command seq " + std::to_string(s.seq) + ": answers state " + std::to_string(state) +
                                      " after the writer already answered " + std::to_string(stream.last_state_seq));
  }
  if (stream.first_state_seq < 0) stream.first_state_seq = state;
  stream.last_state_seq = std::max(stream.last_state_seq, state);
  if (std::find(stream.controller_ids.begin(), stream.controller_ids.end(), s.controller_id) ==
      stream.controller_ids.end()) {
    stream.controller_ids.push_back(s.controller_id);
  }
  const auto& ids = config_.accepted_controller_ids;
  if (std::find(ids.begin(), ids.end(), s.controller_id) == ids.end()) {
    problem_locked(stream, false, "command seq " + std::to_string(s.seq) + ": controller_id " +
                                      std::to_string(s.controller_id) + " is not among loop.accepted_controller_ids");
    return;
  }
  if (state >= 0 && state < (1LL << 32)) {
    if (static_cast<std::size_t>(state) >= answered_.size()) answered_.resize(static_cast<std::size_t>(state) + 1);
    answered_[static_cast<std::size_t>(state)] = true;
  }
}

void Observer::on_sample(const scara_msg_ControllerStatus& s, dds_instance_handle_t writer) {
  std::lock_guard<std::mutex> lock(mutex_);
  StreamStats& stream = stream_locked("controller_status", writer);
  sequence_locked(stream, "controller_status", s.seq);
  send_time_locked(stream, "controller_status", s.send_time_ns, s.seq);
  if (!std::isfinite(s.sim_time_s)) problem_locked(stream, true, "controller_status: sim_time_s not finite");
  if (!std::isfinite(s.adaptive_weight_norm)) {
    problem_locked(stream, true, "controller_status: adaptive_weight_norm not finite");
  }
  if (find_control_law(static_cast<std::int32_t>(s.kind)) == nullptr) {  // the registry's wire codes
    problem_locked(stream, false, "controller_status seq " + std::to_string(s.seq) + ": kind " +
                                      std::to_string(s.kind) + " is not a registered control law (" +
                                      control_law_list() + ")");
  }
  if (s.commands_sent > s.states_received + 1) {
    problem_locked(stream, false, "controller_status seq " + std::to_string(s.seq) + ": more commands (" +
                                      std::to_string(s.commands_sent) + ") than states received (" +
                                      std::to_string(s.states_received) + ")");
  }
  last_status_ = s;
}

void Observer::on_sample(const scara_msg_Metrics& s, dds_instance_handle_t writer) {
  std::lock_guard<std::mutex> lock(mutex_);
  StreamStats& stream = stream_locked("metrics", writer);
  ++stream.samples;  // seq carries the period count, not a counter: no sequence check
  if (stream.first_seq < 0) stream.first_seq = static_cast<std::int64_t>(s.seq);
  stream.last_seq = static_cast<std::int64_t>(s.seq);
  send_time_locked(stream, "metrics", s.send_time_ns, s.seq);
  if (!std::isfinite(s.sim_time_s) || !std::isfinite(s.diverged_at_s)) {
    problem_locked(stream, true, "metrics: sim_time_s or diverged_at_s not finite");
  }
  if (s.clock_mode != 1 && s.clock_mode != 2) {
    problem_locked(stream, false, "metrics: clock_mode " + std::to_string(s.clock_mode) + " is neither 1 nor 2");
  }
  if (s.seq != s.periods) {
    problem_locked(stream, false, "metrics: seq " + std::to_string(s.seq) + " != periods " + std::to_string(s.periods));
  }
  if (s.final_report) final_ = s;
}

void Observer::on_sample(const scara_msg_MonitorStatus& s, dds_instance_handle_t writer) {
  std::lock_guard<std::mutex> lock(mutex_);
  StreamStats& stream = stream_locked("monitor_status", writer);
  sequence_locked(stream, "monitor_status", s.seq);
  send_time_locked(stream, "monitor_status", s.send_time_ns, s.seq);
  sim_time_locked(stream, "monitor_status", s.seq, s.sim_time_s, s.rows_recorded);
}

#ifdef SCARA_HAVE_ARBITRATION
void Observer::on_sample(const scara_msg_PromotionRequest& s, dds_instance_handle_t writer) {
  std::lock_guard<std::mutex> lock(mutex_);
  StreamStats& stream = stream_locked("promotion", writer);
  sequence_locked(stream, "promotion", s.seq);
  send_time_locked(stream, "promotion", s.send_time_ns, s.seq);
  if (!std::isfinite(s.sim_time_s)) problem_locked(stream, true, "promotion: sim_time_s not finite");
  const auto& ids = config_.accepted_controller_ids;
  if (std::find(ids.begin(), ids.end(), s.controller_id) == ids.end()) {
    problem_locked(stream, false, "promotion seq " + std::to_string(s.seq) + ": controller_id " +
                                      std::to_string(s.controller_id) + " is not among loop.accepted_controller_ids");
  }
  promotions_.push_back({{"controller_id", s.controller_id}, {"sim_time_s", s.sim_time_s}});
}

void Observer::on_sample(const scara_msg_ArbitrationStatus& s, dds_instance_handle_t writer) {
  std::lock_guard<std::mutex> lock(mutex_);
  StreamStats& stream = stream_locked("arbitration", writer);
  sequence_locked(stream, "arbitration", s.seq);
  send_time_locked(stream, "arbitration", s.send_time_ns, s.seq);
  sim_time_locked(stream, "arbitration", s.seq, s.sim_time_s, s.since_period);
  if (s.reason < 0 || s.reason > 2) {
    problem_locked(stream, false, "arbitration seq " + std::to_string(s.seq) + ": reason " + std::to_string(s.reason) +
                                      " is none of 0 (initial), 1 (swap), 2 (failover)");
  }
  arbitration_.push_back({{"active_controller_id", s.active_controller_id},
                          {"previous_controller_id", s.previous_controller_id},
                          {"since_period", s.since_period},
                          {"reason", s.reason}});
}
#endif

bool Observer::final_seen() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return final_.has_value();
}

// The plant's final Metrics as seen here, and the states no command answered (mutex_ held).
void Observer::add_final_locked(nlohmann::json& out) const {
  if (final_) {
    const std::uint64_t periods = final_->periods;
    std::uint64_t unanswered = 0;
    for (std::uint64_t k = 0; k < periods; ++k) {
      if (k >= answered_.size() || !answered_[static_cast<std::size_t>(k)]) ++unanswered;
    }
    out["periods"] = periods;
    out["unanswered_states"] = unanswered;
    out["final_metrics"] = {{"clock_mode", final_->clock_mode},
                            {"periods", final_->periods},
                            {"deadline_misses", final_->deadline_misses},
                            {"rejected_non_finite", final_->rejected_non_finite},
                            {"rejected_stale", final_->rejected_stale},
                            {"rejected_unknown_controller", final_->rejected_unknown_controller},
                            {"rejected_late", final_->rejected_late},
                            {"diverged", final_->diverged}};
  }
}

nlohmann::json Observer::summary() const {
  std::lock_guard<std::mutex> lock(mutex_);
  nlohmann::json topics = nlohmann::json::object();
  bool every_topic = true;
  std::uint64_t gaps = 0, out_of_order = 0, non_finite = 0, implausible = 0;
  auto report_topic = [&](const char* topic, bool required) {
    nlohmann::json writers = nlohmann::json::array();
    std::uint64_t samples = 0;
    const auto found = streams_.find(topic);
    if (found != streams_.end()) {
      for (const dds_instance_handle_t handle : writer_order_.at(topic)) {
        const StreamStats& s = found->second.at(handle);
        nlohmann::json w = {{"samples", s.samples},        {"first_seq", s.first_seq},
                            {"last_seq", s.last_seq},      {"gaps", s.gaps},
                            {"out_of_order", s.out_of_order}, {"non_finite", s.non_finite},
                            {"implausible", s.implausible}, {"repeats", s.repeats}};
        if (std::string(topic) == "command") {
          w["first_state_seq"] = s.first_state_seq;
          w["last_state_seq"] = s.last_state_seq;
          w["controller_ids"] = s.controller_ids;
        }
        writers.push_back(w);
        samples += s.samples;
        gaps += s.gaps;
        out_of_order += s.out_of_order;
        non_finite += s.non_finite;
        implausible += s.implausible;
      }
    }
    if (samples == 0 && required) every_topic = false;
    topics[topic] = {{"samples", samples}, {"writers", writers}};
  };
  for (const char* topic : kTopics) report_topic(topic, true);
#ifdef SCARA_HAVE_ARBITRATION
  for (const char* topic : kOptionalTopics) report_topic(topic, false);
#endif
  nlohmann::json out = {{"vendor", "cyclonedds"},       {"topics", topics},
                        {"every_topic_seen", every_topic}, {"gaps", gaps},
                        {"out_of_order", out_of_order}, {"non_finite", non_finite},
                        {"implausible", implausible},   {"problems_total", problems_total_},
                        {"problems", problems_},        {"final_metrics_seen", final_.has_value()}};
  add_final_locked(out);
  if (last_status_) {
    out["last_controller_status"] = {{"controller_id", last_status_->controller_id},
                                     {"states_received", last_status_->states_received},
                                     {"commands_sent", last_status_->commands_sent}};
  }
#ifdef SCARA_HAVE_ARBITRATION
  out["arbitration"] = arbitration_;
  out["promotion_requests"] = promotions_;
#endif
  out["ok"] = every_topic && gaps == 0 && out_of_order == 0 && non_finite == 0 && implausible == 0 &&
              final_.has_value();
  return out;
}

}  // namespace scara::cyclone_observer

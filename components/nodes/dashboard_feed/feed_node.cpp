#include "feed_node.hpp"

#include <chrono>
#include <cmath>
#include <string>
#include <thread>

#include <nlohmann/json.hpp>

#include "conversions.hpp"
#include "scara/dds/signals.hpp"
#include "scara_msgsPubSubTypes.h"

namespace scara::dashboard_feed {

using namespace eprosima::fastdds::dds;

namespace {
LiveView::Config view_config(const Scenario& scenario, const Options& o) {
  LiveView::Config c;
  c.periods_per_bucket = o.periods_per_bucket;
  c.realtime = o.realtime;
  c.slack_ns = static_cast<std::int64_t>(std::llround(o.deadline_fraction * scenario.control_period_s * 1e9));
  return c;
}
}  // namespace

FeedNode::FeedNode(const Scenario& scenario, const dds::DdsConfig& config, Options options)
    : NodeBase(scenario, config, std::move(options)),
      period_s_(scenario.control_period_s),
      view_(view_config(scenario_, options_)) {
  buckets_.reserve(4096);
  misses_.reserve(4096);
  state_listener_ = std::make_unique<dds::TakeListener<msg::JointState, FeedNode>>(*this);
  reference_listener_ = std::make_unique<dds::TakeListener<msg::JointReference, FeedNode>>(*this);
  decision_listener_ = std::make_unique<dds::TakeListener<msg::LoopDecision, FeedNode>>(*this);
  metrics_listener_ = std::make_unique<dds::TakeListener<msg::Metrics, FeedNode>>(*this);
  participant_ = std::make_unique<dds::Participant>(config_, options_.domain, "scara_dashboard_feed");
  auto& p = *participant_;
  // Best effort and VOLATILE (deploy/dds/topics.yaml dashboard_reader_profile): no acknowledgement
  // into the plant, nothing replayed; joining a running loop costs its writers nothing.
  const std::string& watch = config_.dashboard_reader_profile;
  // The observers' copy of the state (written once each period closed): never the critical state.
  p.reader(p.topic(config_.observed_state, TypeSupport(new msg::JointStatePubSubType())), watch,
           state_listener_.get());
  p.reader(p.topic(config_.reference, TypeSupport(new msg::JointReferencePubSubType())), watch,
           reference_listener_.get());
  p.reader(p.topic(config_.decision, TypeSupport(new msg::LoopDecisionPubSubType())), watch,
           decision_listener_.get());
  p.reader(p.topic(config_.metrics, TypeSupport(new msg::MetricsPubSubType())), config_.metrics.reader_profile,
           metrics_listener_.get());
}

FeedNode::~FeedNode() = default;

void FeedNode::on_sample(const msg::JointState& s) {
  std::lock_guard<std::mutex> lock(mutex_);
  view_.on_state(s.seq(), position_of(s), s.previous_latency_ns(), s.deadline_misses(), s.wake_late_ns());
  if (s.sim_time_s() > newest_sim_time_s_) newest_sim_time_s_ = s.sim_time_s();
  ++states_;
}

void FeedNode::on_sample(const msg::JointReference& s) {
  std::lock_guard<std::mutex> lock(mutex_);
  view_.on_reference(s.seq(), position_of(s));
  ++references_;
}

void FeedNode::on_sample(const msg::LoopDecision& s) {
  std::lock_guard<std::mutex> lock(mutex_);
  view_.on_decision(s.seq(), torque_of(s), s.active_controller_id());
  ++decisions_;
}

void FeedNode::on_sample(const msg::Metrics& s) {
  if (!s.final_report()) return;
  std::lock_guard<std::mutex> lock(mutex_);
  final_ = s;
}

bool FeedNode::write_frame(std::FILE* out, bool last) {
  nlohmann::json frame;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (last) view_.finish();
    view_.take_buckets(buckets_);
    view_.take_misses(misses_);
    frame = {{"type", last ? "end" : "loop"},
             {"sim_time_s", newest_sim_time_s_},
             {"newest_period", view_.started() ? nlohmann::json(view_.newest_period()) : nlohmann::json(nullptr)},
             {"received", {{"states", states_}, {"references", references_}, {"decisions", decisions_}}},
             {"late_samples", view_.late_samples()},
             {"misses", {{"host", view_.miss_counts().host}, {"loop", view_.miss_counts().loop}}}};
    if (last && final_) {
      frame["plant"] = {{"periods", final_->periods()},
                        {"deadline_misses", final_->deadline_misses()},
                        {"misses_host", final_->misses_host()},
                        {"misses_loop", final_->misses_loop()},
                        {"safe_stop", final_->safe_stop()},
                        {"latency_p50_us", static_cast<double>(final_->latency_p50_ns()) / 1000.0},
                        {"latency_p99_us", static_cast<double>(final_->latency_p99_ns()) / 1000.0}};
    }
  }
  if (buckets_.empty() && misses_.empty() && !last) return false;
  nlohmann::json& b = frame["buckets"] = nlohmann::json::array();
  for (const LiveBucket& bucket : buckets_) b.push_back(bucket_json(bucket, period_s_));
  nlohmann::json& m = frame["miss_events"] = nlohmann::json::array();
  for (const LiveMiss& miss : misses_) m.push_back(miss_json(miss, period_s_));
  const std::string line = frame.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace) + "\n";
  std::fwrite(line.data(), 1, line.size(), out);
  std::fflush(out);
  return true;
}

std::uint64_t FeedNode::run(std::FILE* out) {
  std::uint64_t frames = 0;
  const auto every = std::chrono::duration<double>(options_.frame_every_s);
  while (!dds::stop_requested()) {
    std::this_thread::sleep_for(every);
    bool ended;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      ended = final_.has_value();
    }
    if (ended) {
      // The plant's figures come after its last state and decision (one writer each, reliable):
      // give the best-effort loop readers a moment for the stragglers, then close every bucket.
      std::this_thread::sleep_for(std::chrono::milliseconds(200));
      break;
    }
    if (write_frame(out, false)) ++frames;
  }
  write_frame(out, true);
  return frames + 1;
}

}  // namespace scara::dashboard_feed

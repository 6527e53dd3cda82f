#pragma once
/// scara_dashboard_feed's node: subscribes to the loop's state, reference and decision topics and
/// to the plant's final Metrics, feeds the LiveView core (scara/monitor/live_view.hpp) and writes
/// its decimated frames, one JSON object per line, to an output stream (deploy/dashboard reads them
/// from its stdout and streams them to the page; docs/dashboard.md).
///
/// Never on the loop's path: its readers use deploy/dds/topics.yaml's dashboard_reader_profile
/// (BEST_EFFORT, VOLATILE: no acknowledgement into the plant, nothing replayed, no part in lockstep
/// flow control: the plant never waits for this node), and it writes nothing on DDS. Listeners feed the core under a mutex;
/// the main thread takes the closed buckets every frame period and writes them.

#include <cstdint>
#include <cstdio>
#include <memory>
#include <mutex>
#include <optional>
#include <vector>

#include "scara/dds/config.hpp"
#include "scara/dds/node_base.hpp"
#include "scara/dds/participant.hpp"
#include "scara/dds/take_listener.hpp"
#include "scara/monitor/live_view.hpp"
#include "scara/scenario/scenario.hpp"
#include "scara_msgs.h"

namespace scara::dashboard_feed {

struct Options {
  int domain = 0;
  bool realtime = false;
  double deadline_fraction = 0.9;  ///< the plant's --deadline-fraction: a miss's slack is f·T
  std::uint32_t periods_per_bucket = 20;
  double frame_every_s = 0.02;     ///< one output line per 20 ms at most (≈ 50 Hz)
};

class FeedNode : public dds::NodeBase<Options> {
 public:
  FeedNode(const Scenario& scenario, const dds::DdsConfig& config, Options options);  // throws
  ~FeedNode();

  /// Writes frames to `out` until a stop request or the plant's final Metrics (then the last
  /// buckets and an "end" frame). Returns the number of frames written.
  std::uint64_t run(std::FILE* out);

 private:
  template <typename, typename>
  friend class dds::TakeListener;  // calls on_sample
  void on_sample(const msg::JointState& sample);
  void on_sample(const msg::JointReference& sample);
  void on_sample(const msg::LoopDecision& sample);
  void on_sample(const msg::Metrics& sample);
  bool write_frame(std::FILE* out, bool last);

  double period_s_;
  std::mutex mutex_;
  LiveView view_;
  std::optional<msg::Metrics> final_;
  double newest_sim_time_s_ = 0.0;
  std::uint64_t states_ = 0, references_ = 0, decisions_ = 0;
  std::vector<LiveBucket> buckets_;
  std::vector<LiveMiss> misses_;

  std::unique_ptr<dds::TakeListener<msg::JointState, FeedNode>> state_listener_;
  std::unique_ptr<dds::TakeListener<msg::JointReference, FeedNode>> reference_listener_;
  std::unique_ptr<dds::TakeListener<msg::LoopDecision, FeedNode>> decision_listener_;
  std::unique_ptr<dds::TakeListener<msg::Metrics, FeedNode>> metrics_listener_;
  std::unique_ptr<dds::Participant> participant_;
};

}  // namespace scara::dashboard_feed

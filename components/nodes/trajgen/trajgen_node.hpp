#pragma once
// scara_trajgen's node: publishes JointReference k = x_1d(t_k), t_k = k T — exactly the sample
// the in-process loop uses for period k.
//
// Clocking (docs/dds.md): trajgen has no clock of its own; it is driven by the plant's observer
// copy of the state (written once period k closed, so trajgen never wakes on the critical path)
// and keeps a lookahead of L periods (deploy/dds/topics.yaml loop.reference_lookahead). Before the
// loop starts it publishes references 0 … L−1; whenever it receives the copy of state k it makes
// sure every reference up to k + L has been published. So reference k is normally on the wire
// L − 1 periods before state k, in lockstep and realtime alike, and the controller pairs them by k.

#include <cstdint>
#include <memory>

#include "scara/dds/config.hpp"
#include "scara/dds/node_base.hpp"
#include "scara/dds/participant.hpp"
#include "scara/dds/take_listener.hpp"
#include "scara/scenario/scenario.hpp"
#include "scara/trajgen/trajectory.hpp"
#include "scara_msgs.h"

namespace scara::trajgen_node {

struct Options {
  int trajectory = 1;
  int domain = 0;
  int expect_reference_readers = 2;  // controller, monitor
  double discovery_timeout_s = 20.0;
  bool realtime = false;  // realtime clock: the state reader (only a clock here) uses its realtime profile
};

class TrajgenNode : public dds::NodeBase<Options> {
 public:
  TrajgenNode(const Scenario& scenario, const dds::DdsConfig& config, Options options);  // throws
  ~TrajgenNode();

  // Waits for the controller and monitor, publishes the first L references, then subscribes to
  // the state's observer copy (the plant waits for that subscription before period 0).
  bool start();
  std::uint64_t published() const noexcept { return next_; }
  // At a stop: waits up to `timeout_s` until every reader (the monitor above all) has acknowledged
  // the references, as the plant does for its states. A monitor that lags behind the loop (it may,
  // by the window) still has the last references to receive when trajgen is told to stop; without
  // this they were lost with trajgen's participant. True: all acknowledged.
  bool flush(double timeout_s);

 private:
  template <typename, typename>
  friend class dds::TakeListener;  // calls on_sample
  void publish_through(std::uint64_t last);  // publishes next_ … last
  void on_sample(const msg::JointState& state);

  TrajectoryGenerator generator_;
  std::uint64_t lookahead_;
  std::uint64_t next_ = 0;  // only the state listener touches it once started
  msg::JointReference reference_msg_;

  std::unique_ptr<dds::TakeListener<msg::JointState, TrajgenNode>> listener_;
  std::unique_ptr<dds::Participant> participant_;
  eprosima::fastdds::dds::Topic* state_topic_ = nullptr;
  eprosima::fastdds::dds::DataWriter* reference_writer_ = nullptr;
  eprosima::fastdds::dds::DataReader* state_reader_ = nullptr;
};

}  // namespace scara::trajgen_node

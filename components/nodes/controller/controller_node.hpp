#pragma once
// scara_controller's node: the Fast DDS transport of the controller runner
// (scara/controller/controller_runner.hpp), which decides everything a controller does with each
// state and reference: the pairing of state k with reference k (τ_k = update(t_k = k T, state_k,
// ref_k), as in-process), the injected faults (--fault: dropped states and references, silent,
// nan, late), the join period of a scripted swap, tracking mode and the status cadence. The
// Cyclone DDS controller is the same runner on Cyclone's C API.
//
// The command is computed and written inside the state reader's listener (no hand-off to another
// thread: measured cheaper). The two listeners can run on different transport threads, so the
// runner is guarded by one mutex that is uncontended in practice.
//
// Active or standby is the plant's decision, not the controller's (docs/deployment.md): every
// controller answers every state exactly the same way; the plant applies the active's answer. A
// standby that should take over (hot swap) publishes one PromotionRequest with its own id once it
// has settled (request_promotion(), called by main after --promote-after answered states).

#include <array>
#include <cstdint>
#include <memory>
#include <mutex>
#include <string>

#include "scara/controller/controller_runner.hpp"
#include "scara/controller/tracking_controller.hpp"
#include "scara/dds/config.hpp"
#include "scara/dds/node_base.hpp"
#include "scara/dds/participant.hpp"
#include "scara/dds/take_listener.hpp"
#include "scara/loop/fault_schedule.hpp"
#include "scara/scenario/scenario.hpp"
#include "scara_msgs.h"

namespace scara::controller_node {

struct Options : ControllerProcessOptions {
  bool realtime = false;  // the loop runs on the realtime clock: the state reader uses its realtime profile
};

class ControllerNode : public dds::NodeBase<Options> {
 public:
  ControllerNode(const Scenario& scenario, const dds::DdsConfig& config, Options options);  // throws
  ~ControllerNode();

  // Waits until the plant reads our commands (the only reader: the monitor reads decisions), then
  // subscribes to the state (so the plant, which waits for its state readers, starts only once we
  // are ready).
  bool start();
  void publish_status();
  std::uint64_t commands_sent() const;
  // Readers of our commands ever matched (1 in a deployment: the plant; docs/dds.md).
  int command_readers_ever_matched() const { return dds::readers_ever_matched(command_writer_); }
  // Publishes a PromotionRequest naming this controller (off the hot path).
  void request_promotion();
  // Lockstep: the states that never arrived (count 0: none). When some are lost the node has asked
  // for a stop; main names them and exits kExitLostSample.
  ControllerRunner::LostStates lost_states() const;
  const std::string& state_topic_name() const { return config_.state.name; }

 private:
  template <typename, typename>
  friend class dds::TakeListener;  // calls on_sample

  void on_sample(const msg::JointState& state);          // state listener thread
  void on_sample(const msg::JointReference& reference);  // reference listener thread
  void write_locked(const ControllerRunner::Output& out);  // the runner's answers and status; mutex_ held
  void write_status_locked();  // fills and writes ControllerStatus; mutex_ held

  std::unique_ptr<TrackingController> controller_;
  std::int32_t wire_kind_ = 0;  // ControllerStatus.kind (the registry's code for options_.kind)
  double period_s_;

  mutable std::mutex mutex_;  // guards everything below
  ControllerRunner runner_;
  std::uint64_t written_ = 0, status_seq_ = 0;  // TorqueCommand.seq: this writer's count
  msg::TorqueCommand command_msg_;
  msg::ControllerStatus status_msg_;

  std::unique_ptr<dds::TakeListener<msg::JointState, ControllerNode>> state_listener_;
  std::unique_ptr<dds::TakeListener<msg::JointReference, ControllerNode>> reference_listener_;
  std::unique_ptr<dds::Participant> participant_;
  eprosima::fastdds::dds::Topic* state_topic_ = nullptr;
  eprosima::fastdds::dds::DataReader* state_reader_ = nullptr;
  eprosima::fastdds::dds::DataReader* reference_reader_ = nullptr;
  eprosima::fastdds::dds::DataWriter* command_writer_ = nullptr;
  eprosima::fastdds::dds::DataWriter* status_writer_ = nullptr;
  eprosima::fastdds::dds::DataWriter* promotion_writer_ = nullptr;
  msg::PromotionRequest promotion_msg_;
};

}  // namespace scara::controller_node

#include "controller_node.hpp"

#include <limits>

#include <fastdds/dds/subscriber/SampleInfo.hpp>

#include "conversions.hpp"
#include "scara/dds/clock.hpp"
#include "scara/controller/control_laws.hpp"
#include "scara/loop/swap_schedule.hpp"
#include "scara/scenario/factory.hpp"
#include "scara_msgsPubSubTypes.h"

namespace scara::controller_node {

using namespace eprosima::fastdds::dds;

class ControllerNode::StateListener : public DataReaderListener {
 public:
  explicit StateListener(ControllerNode& node) : node_(node) {}
  void on_data_available(DataReader* reader) override {
    SampleInfo info;
    while (reader->take_next_sample(&sample_, &info) == ReturnCode_t::RETCODE_OK) {
      if (info.valid_data) node_.on_state(sample_);
    }
  }

 private:
  ControllerNode& node_;
  msg::JointState sample_;
};

class ControllerNode::ReferenceListener : public DataReaderListener {
 public:
  explicit ReferenceListener(ControllerNode& node) : node_(node) {}
  void on_data_available(DataReader* reader) override {
    SampleInfo info;
    while (reader->take_next_sample(&sample_, &info) == ReturnCode_t::RETCODE_OK) {
      if (info.valid_data) node_.on_reference(sample_);
    }
  }

 private:
  ControllerNode& node_;
  msg::JointReference sample_;
};

ControllerNode::ControllerNode(const Scenario& scenario, const dds::DdsConfig& config, Options options)
    : scenario_(scenario),
      config_(config),
      options_(std::move(options)),
      controller_(make_controller(options_.kind, scenario_)),
      wire_kind_(control_law(options_.kind).wire_kind),
      period_s_(scenario_.control_period_s) {
  controller_->reset();
  // A scripted swap's controller joins at J (loop/swap_schedule.hpp): states before J are not
  // answered, as if already done, so its first update() is at J, as in the in-process loop.
  if (const std::int64_t join = loop::join_period(options_.join_at_s, period_s_); join > 0) pairing_.answered(join - 1);
  state_listener_ = std::make_unique<StateListener>(*this);
  reference_listener_ = std::make_unique<ReferenceListener>(*this);
  participant_ = std::make_unique<dds::Participant>(config_, options_.domain, "scara_controller");
  state_topic_ = participant_->topic(config_.state, TypeSupport(new msg::JointStatePubSubType()));
  Topic* reference = participant_->topic(config_.reference, TypeSupport(new msg::JointReferencePubSubType()));
  Topic* command = participant_->topic(config_.command, TypeSupport(new msg::TorqueCommandPubSubType()));
  Topic* status = participant_->topic(config_.controller_status, TypeSupport(new msg::ControllerStatusPubSubType()));
  reference_reader_ = participant_->reader(reference, config_.reference.reader_profile, reference_listener_.get());
  command_writer_ = participant_->writer(command, config_.command.writer_profile);
  status_writer_ = participant_->writer(status, config_.controller_status.writer_profile);
  Topic* promotion = participant_->topic(config_.promotion, TypeSupport(new msg::PromotionRequestPubSubType()));
  promotion_writer_ = participant_->writer(promotion, config_.promotion.writer_profile);
}

void ControllerNode::request_promotion() {
  std::lock_guard<std::mutex> lock(mutex_);
  promotion_msg_.seq(promotion_msg_.seq() + 1);
  promotion_msg_.sim_time_s(pairing_.last_answered() < 0 ? 0.0 : static_cast<double>(pairing_.last_answered()) * period_s_);
  promotion_msg_.send_time_ns(dds::monotonic_ns());
  promotion_msg_.controller_id(options_.controller_id);
  promotion_writer_->write(&promotion_msg_);
}

ControllerNode::~ControllerNode() {
  publish_status();
  participant_.reset();  // no listener runs after this
}

bool ControllerNode::start() {
  const bool matched = dds::wait_until(
      [&] { return dds::matched_readers(command_writer_) >= options_.expect_command_readers; },
      options_.discovery_timeout_s);
  if (!matched) return false;
  state_reader_ = participant_->reader(state_topic_, config_.state.reader_profile_for(options_.realtime),
                                      state_listener_.get());
  return true;
}

std::uint64_t ControllerNode::commands_sent() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return commands_sent_;
}

void ControllerNode::publish_status() {
  std::lock_guard<std::mutex> lock(mutex_);
  write_status_locked(pairing_.last_answered() < 0 ? 0.0 : static_cast<double>(pairing_.last_answered()) * period_s_);
}

void ControllerNode::write_status_locked(double sim_time_s) {
  status_msg_.seq(status_seq_++);
  status_msg_.sim_time_s(sim_time_s);
  status_msg_.send_time_ns(dds::monotonic_ns());
  status_msg_.controller_id(options_.controller_id);
  status_msg_.kind(wire_kind_);
  status_msg_.states_received(pairing_.states_received());
  status_msg_.commands_sent(commands_sent_);
  status_msg_.reference_waits(pairing_.reference_waits());
  status_msg_.adaptive_weight_norm(controller_->adaptive_weight_norm());
  status_writer_->write(&status_msg_);
}

void ControllerNode::on_state(const msg::JointState& state) {
  std::lock_guard<std::mutex> lock(mutex_);
  const auto k = static_cast<std::int64_t>(state.seq());
  if (holding_ && k > static_cast<std::int64_t>(held_command_.state_seq())) {
    // Injected late: the answer held back goes out now that a newer state shows its period closed.
    command_writer_->write(&held_command_);
    holding_ = false;
  }
  if (options_.faults.state_dropped(k)) return;  // injected: this state never reached us
  if (const JointReference* reference = pairing_.on_state(k, state)) answer_locked(state, *reference);
}

void ControllerNode::on_reference(const msg::JointReference& reference) {
  std::lock_guard<std::mutex> lock(mutex_);
  const auto k = static_cast<std::int64_t>(reference.seq());
  if (options_.faults.reference_dropped(k)) return;  // injected: this reference never reached us
  // The parked state stays where it is while it is answered (answered() only clears the flag).
  if (const msg::JointState* parked = pairing_.on_reference(k, from_msg(reference))) {
    answer_locked(*parked, pairing_.reference(k));
  }
}

void ControllerNode::answer_locked(const msg::JointState& state, const JointReference& reference) {
  const auto k = static_cast<std::int64_t>(state.seq());
  pairing_.answered(k);
  const std::int32_t id = options_.controller_id;
  if (options_.faults.silent(id, k)) return;  // injected: stalled, the control law does not run
  const double t = static_cast<double>(k) * period_s_;  // t_k = k T, as in the in-process loop
  const std::int64_t compute_start_ns = dds::monotonic_ns();
  tracking_.applied(*controller_, k - 1, applied_torque_of(state));  // tracking mode, if ours was not applied
  JointVector torque = controller_->update(t, from_msg(state), reference);
  const std::int64_t compute_end_ns = dds::monotonic_ns();
  tracking_.answered(k, torque);
  if (options_.faults.non_finite(id, k)) torque.setConstant(std::numeric_limits<double>::quiet_NaN());
  to_msg(torque, state, commands_sent_, id, controller_->adaptive_weight_norm(), compute_end_ns, command_msg_);
  set_compute_time(compute_end_ns - compute_start_ns, command_msg_);  // the monitor's compute-time figures
  if (options_.faults.late(id, k)) {
    held_command_ = command_msg_;  // sent when the next state arrives (on_state)
    holding_ = true;
  } else {
    command_writer_->write(&command_msg_);
  }
  ++commands_sent_;
  if (options_.status_every > 0 && commands_sent_ % static_cast<std::uint64_t>(options_.status_every) == 0) {
    write_status_locked(t);
  }
}

}  // namespace scara::controller_node

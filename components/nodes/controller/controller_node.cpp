#include "controller_node.hpp"

#include <limits>

#include "conversions.hpp"
#include "scara/dds/clock.hpp"
#include "scara/dds/signals.hpp"
#include "scara/controller/control_laws.hpp"
#include "scara/scenario/factory.hpp"
#include "scara_msgsPubSubTypes.h"

namespace scara::controller_node {

using namespace eprosima::fastdds::dds;

ControllerNode::ControllerNode(const Scenario& scenario, const dds::DdsConfig& config, Options options)
    : NodeBase(scenario, config, std::move(options)),
      controller_(make_controller(options_.kind, scenario_)),
      wire_kind_(control_law(options_.kind).wire_kind),
      period_s_(scenario_.control_period_s),
      runner_(*controller_, options_.runner(period_s_, !options_.realtime), period_s_, &dds::monotonic_ns) {
  state_listener_ = std::make_unique<dds::TakeListener<msg::JointState, ControllerNode>>(*this);
  reference_listener_ = std::make_unique<dds::TakeListener<msg::JointReference, ControllerNode>>(*this);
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
  promotion_msg_.sim_time_s(runner_.last_answered_time_s());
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
  return runner_.answers();
}

void ControllerNode::publish_status() {
  std::lock_guard<std::mutex> lock(mutex_);
  write_status_locked();
}

void ControllerNode::write_status_locked() {
  status_msg_.seq(status_seq_++);
  status_msg_.sim_time_s(runner_.last_answered_time_s());
  status_msg_.send_time_ns(dds::monotonic_ns());
  status_msg_.controller_id(options_.controller_id);
  status_msg_.kind(wire_kind_);
  status_msg_.states_received(runner_.states_received());
  status_msg_.commands_sent(runner_.answers());
  status_msg_.reference_waits(runner_.reference_waits());
  status_msg_.adaptive_weight_norm(controller_->adaptive_weight_norm());
  status_writer_->write(&status_msg_);
}

void ControllerNode::on_sample(const msg::JointState& state) {
  std::lock_guard<std::mutex> lock(mutex_);
  write_locked(runner_.on_state(from_msg(state)));
}

void ControllerNode::on_sample(const msg::JointReference& reference) {
  std::lock_guard<std::mutex> lock(mutex_);
  write_locked(runner_.on_reference(static_cast<std::int64_t>(reference.seq()), from_msg(reference)));
}

ControllerRunner::LostStates ControllerNode::lost_states() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return runner_.lost_states();
}

void ControllerNode::write_locked(const ControllerRunner::Output& out) {
  if (out.lost.count > 0) dds::request_stop();  // main names the lost periods (no logging here)
  for (const ControllerAnswer* a : {out.release, out.answer}) {
    if (a == nullptr) continue;
    to_msg(*a, written_++, options_.controller_id, command_msg_);
    command_writer_->write(&command_msg_);
  }
  if (out.status_due) write_status_locked();
}

}  // namespace scara::controller_node

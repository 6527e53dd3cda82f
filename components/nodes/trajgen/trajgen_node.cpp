#include "trajgen_node.hpp"

#include "conversions.hpp"
#include "scara/dds/clock.hpp"
#include "scara/scenario/factory.hpp"
#include "scara_msgsPubSubTypes.h"

namespace scara::trajgen_node {

using namespace eprosima::fastdds::dds;

TrajgenNode::TrajgenNode(const Scenario& scenario, const dds::DdsConfig& config, Options options)
    : NodeBase(scenario, config, std::move(options)),
      generator_(make_trajectory(options_.trajectory, scenario_)),
      lookahead_(static_cast<std::uint64_t>(config_.reference_lookahead)) {
  listener_ = std::make_unique<dds::TakeListener<msg::JointState, TrajgenNode>>(*this);
  participant_ = std::make_unique<dds::Participant>(config_, options_.domain, "scara_trajgen");
  // The observers' copy of state k (written once k closed): trajgen's wake-up stays off the
  // critical path, and its lookahead L keeps reference k + 1 ahead of state k + 1 regardless.
  state_topic_ = participant_->topic(config_.observed_state, TypeSupport(new msg::JointStatePubSubType()));
  Topic* reference = participant_->topic(config_.reference, TypeSupport(new msg::JointReferencePubSubType()));
  reference_writer_ = participant_->writer(reference, config_.reference.writer_profile);
}

TrajgenNode::~TrajgenNode() { participant_.reset(); }

bool TrajgenNode::flush(double timeout_s) {
  return reference_writer_->wait_for_acknowledgments(eprosima::fastrtps::Duration_t(timeout_s)) ==
         eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK;
}

bool TrajgenNode::start() {
  const bool matched = dds::wait_until(
      [&] { return dds::matched_readers(reference_writer_) >= options_.expect_reference_readers; },
      options_.discovery_timeout_s);
  if (!matched) return false;
  publish_through(lookahead_ - 1);
  state_reader_ = participant_->reader(state_topic_, config_.observed_state.reader_profile_for(options_.realtime),
                                      listener_.get());
  return true;
}

void TrajgenNode::publish_through(std::uint64_t last) {
  const double period_s = scenario_.control_period_s;
  for (; next_ <= last; ++next_) {
    const double t = static_cast<double>(next_) * period_s;  // t_k = k T, as in the in-process loop
    to_msg(generator_.sample(t), next_, dds::monotonic_ns(), reference_msg_);
    reference_writer_->write(&reference_msg_);
  }
}

void TrajgenNode::on_sample(const msg::JointState& state) { publish_through(state.seq() + lookahead_); }

}  // namespace scara::trajgen_node

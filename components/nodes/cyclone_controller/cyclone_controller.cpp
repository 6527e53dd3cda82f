#include "cyclone_controller.hpp"

#include "conversions.hpp"
#include "scara/dds/clock.hpp"
#include "scara/dds/signals.hpp"
#include "scara/controller/control_laws.hpp"
#include "scara/scenario/factory.hpp"

#include <chrono>
#include <functional>
#include <thread>

namespace scara::cyclone_controller {

CycloneControllerNode::CycloneControllerNode(const Scenario& scenario, const dds::DdsConfig& config,
                                             const cyclone::QosProfiles& profiles, Options options)
    : NodeBase(scenario, config, std::move(options)),
      command_qos_(profiles.writer(config_.command.writer_profile)),
      controller_(make_controller(options_.kind, scenario_)),
      wire_kind_(control_law(options_.kind).wire_kind),
      period_s_(scenario_.control_period_s),
      runner_(*controller_, options_.runner(period_s_), period_s_, &dds::monotonic_ns) {
  if (options_.ownership_strength) command_qos_.strength = *options_.ownership_strength;
  if (options_.role == Role::kStandby && !command_qos_.exclusive) writing_ = false;
  state_qos_ = profiles.reader(config_.state.reader_profile);
  const cyclone::EndpointQos reference_qos = profiles.reader(config_.reference.reader_profile);
  const cyclone::EndpointQos status_qos = profiles.writer(config_.controller_status.writer_profile);

  participant_ = std::make_unique<cyclone::Participant>(options_.domain, "scara_cyclone_controller");
  state_topic_ = participant_->topic(config_.state, &scara_msg_JointState_desc);
  const dds_entity_t reference = participant_->topic(config_.reference, &scara_msg_JointReference_desc);
  const dds_entity_t command = participant_->topic(config_.command, &scara_msg_TorqueCommand_desc);
  const dds_entity_t status = participant_->topic(config_.controller_status, &scara_msg_ControllerStatus_desc);
  reference_reader_ = participant_->reader(reference, reference_qos, &reference_available, this, "reference");
  command_writer_ = participant_->writer(command, command_qos_, "command");
  status_writer_ = participant_->writer(status, status_qos, "controller status");
#ifdef SCARA_HAVE_ARBITRATION
  const dds_entity_t promotion = participant_->topic(config_.promotion, &scara_msg_PromotionRequest_desc);
  promotion_writer_ = participant_->writer(promotion, profiles.writer(config_.promotion.writer_profile), "promotion");
#endif
}

bool promotion_requests_supported() noexcept {
#ifdef SCARA_HAVE_ARBITRATION
  return true;
#else
  return false;
#endif
}

void CycloneControllerNode::request_promotion() {
#ifdef SCARA_HAVE_ARBITRATION
  std::lock_guard<std::mutex> lock(mutex_);
  scara_msg_PromotionRequest request{};
  request.seq = ++promotion_seq_;
  request.sim_time_s = runner_.last_answered_time_s();
  request.send_time_ns = dds::monotonic_ns();
  request.controller_id = options_.controller_id;
  dds_write(promotion_writer_, &request);
  promotion_requested_after_ = runner_.last_answered();
#else
  throw cyclone::CycloneError("promotion request: this build's idl/scara_msgs.idl has no PromotionRequest (issue 4)");
#endif
}

CycloneControllerNode::~CycloneControllerNode() {
  publish_status();
  participant_.reset();  // deletes every entity; no listener runs after this
}

void CycloneControllerNode::state_available(dds_entity_t reader, void* self) {
  auto* node = static_cast<CycloneControllerNode*>(self);
  scara_msg_JointState sample{};
  void* samples[1] = {&sample};
  dds_sample_info_t info{};
  while (dds_take(reader, samples, &info, 1, 1) > 0) {
    if (info.valid_data) node->on_state(sample);
  }
}

void CycloneControllerNode::reference_available(dds_entity_t reader, void* self) {
  auto* node = static_cast<CycloneControllerNode*>(self);
  scara_msg_JointReference sample{};
  void* samples[1] = {&sample};
  dds_sample_info_t info{};
  while (dds_take(reader, samples, &info, 1, 1) > 0) {
    if (info.valid_data) node->on_reference(sample);
  }
}

bool CycloneControllerNode::start() {
  const bool matched = dds::wait_until(
      [&] { return cyclone::matched_readers(command_writer_) >= options_.expect_command_readers; },
      options_.discovery_timeout_s);
  if (!matched) return false;
  // Created only now, as the Fast DDS controller does: the plant waits for its state readers, so
  // it starts the loop only once this controller can answer.
  state_reader_ = participant_->reader(state_topic_, state_qos_, &state_available, this, "state");
  return true;
}

std::uint64_t CycloneControllerNode::commands_sent() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return commands_sent_;
}

void CycloneControllerNode::on_state(const scara_msg_JointState& state) {
  std::lock_guard<std::mutex> lock(mutex_);
  write_locked(runner_.on_state(from_msg(state)));
}

void CycloneControllerNode::on_reference(const scara_msg_JointReference& reference) {
  std::lock_guard<std::mutex> lock(mutex_);
  write_locked(runner_.on_reference(static_cast<std::int64_t>(reference.seq), from_msg(reference)));
}

void CycloneControllerNode::write_locked(const ControllerRunner::Output& out) {
  if (out.answer != nullptr) last_answer_ = *out.answer;
  if (writing_) {
    for (const ControllerAnswer* a : {out.release, out.answer}) {
      if (a != nullptr) write_command_locked(*a);
    }
  }
  if (out.status_due) write_status_locked();
}

void CycloneControllerNode::write_command_locked(const ControllerAnswer& answer) {
  to_msg(answer, commands_sent_, options_.controller_id, command_msg_);
  command_msg_.send_time_ns = dds::monotonic_ns();
  dds_write(command_writer_, &command_msg_);
  if (first_written_ < 0) first_written_ = answer.period;
  last_written_ = answer.period;
  ++commands_sent_;
}

void CycloneControllerNode::write_status_locked() {
  status_msg_.seq = status_seq_++;
  status_msg_.sim_time_s = runner_.last_answered_time_s();
  status_msg_.send_time_ns = dds::monotonic_ns();
  status_msg_.controller_id = options_.controller_id;
  status_msg_.kind = wire_kind_;
  status_msg_.states_received = runner_.states_received();
  status_msg_.commands_sent = commands_sent_;
  status_msg_.reference_waits = runner_.reference_waits();
  status_msg_.adaptive_weight_norm = controller_->adaptive_weight_norm();
  dds_write(status_writer_, &status_msg_);
}

void CycloneControllerNode::publish_status() {
  std::lock_guard<std::mutex> lock(mutex_);
  write_status_locked();
}

std::string CycloneControllerNode::promote() {
  std::lock_guard<std::mutex> lock(mutex_);
  if (promoted_ || options_.role == Role::kActive) return "already active";
  promoted_ = true;
  promoted_after_state_ = runner_.last_answered();
  std::string what;
  if (command_qos_.exclusive) {
    const int strength = options_.promoted_strength.value_or(command_qos_.strength.value_or(0) + 1000);
    cyclone::QosPtr q(dds_create_qos(), dds_delete_qos);
    dds_qset_ownership_strength(q.get(), strength);
    const dds_return_t rc = dds_set_qos(command_writer_, q.get());
    if (rc < 0) {
      throw cyclone::CycloneError("promote: cannot set the command writer's ownership strength to " +
                                  std::to_string(strength) + " (" + dds_strretcode(rc) + ")");
    }
    command_qos_.strength = strength;
    what = "EXCLUSIVE ownership: command writer strength raised to " + std::to_string(strength);
  } else {
    writing_ = true;
    what = "SHARED ownership: writing commands from state " + std::to_string(runner_.last_answered() + 1);
  }
  // The newest computed answer has not been written by us: write it now (a lockstep plant may be
  // waiting for exactly this period; a realtime plant rejects it as stale if it was answered).
  if (last_answer_.period >= 0 && last_written_ < last_answer_.period) {
    write_command_locked(last_answer_);
    what += "; wrote the pending answer to state " + std::to_string(last_answer_.period);
  }
  return what;
}

nlohmann::json CycloneControllerNode::summary() const {
  std::lock_guard<std::mutex> lock(mutex_);
  nlohmann::json s = {{"vendor", "cyclonedds"},
                      {"kind", options_.kind},
                      {"controller_id", options_.controller_id},
                      {"role", options_.role == Role::kActive ? "active" : "standby"},
                      {"ownership", command_qos_.exclusive ? "EXCLUSIVE" : "SHARED"},
                      {"ownership_strength", command_qos_.strength.value_or(0)},
                      {"promoted", promoted_},
                      {"states_received", runner_.states_received()},
                      {"updates", runner_.answers()},
                      {"commands_sent", commands_sent_},
                      {"reference_waits", runner_.reference_waits()},
                      {"last_answered_state", runner_.last_answered()},
                      {"first_written_state", first_written_},
                      {"last_written_state", last_written_},
                      {"adaptive_weight_norm", controller_->adaptive_weight_norm()}};
  if (promoted_) s["promoted_after_state"] = promoted_after_state_;
  s["promotion_requested"] = promotion_requested_after_ >= 0;
  if (promotion_requested_after_ >= 0) s["promotion_requested_after_state"] = promotion_requested_after_;
  return s;
}

}  // namespace scara::cyclone_controller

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

namespace {

bool wait_until(const std::function<bool()>& ready, double timeout_s) {
  const std::int64_t deadline = dds::monotonic_ns() + static_cast<std::int64_t>(timeout_s * 1e9);
  while (!ready()) {
    if (dds::stop_requested() || dds::monotonic_ns() > deadline) return ready();
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return true;
}

}  // namespace

CycloneControllerNode::CycloneControllerNode(const Scenario& scenario, const dds::DdsConfig& config,
                                             const cyclone::QosProfiles& profiles, Options options)
    : scenario_(scenario),
      config_(config),
      options_(std::move(options)),
      command_qos_(profiles.writer(config_.command.writer_profile)),
      controller_(make_controller(options_.kind, scenario_)),
      wire_kind_(control_law(options_.kind).wire_kind),
      period_s_(scenario_.control_period_s) {
  if (options_.ownership_strength) command_qos_.strength = *options_.ownership_strength;
  if (options_.role == Role::kStandby && !command_qos_.exclusive) writing_ = false;
  controller_->reset();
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
  request.sim_time_s = pairing_.last_answered() < 0 ? 0.0 : static_cast<double>(pairing_.last_answered()) * period_s_;
  request.send_time_ns = dds::monotonic_ns();
  request.controller_id = options_.controller_id;
  dds_write(promotion_writer_, &request);
  promotion_requested_after_ = pairing_.last_answered();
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
  const bool matched = wait_until(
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
  if (const JointReference* reference = pairing_.on_state(static_cast<std::int64_t>(state.seq), state)) {
    answer_locked(state, *reference);
  }
}

void CycloneControllerNode::on_reference(const scara_msg_JointReference& reference) {
  std::lock_guard<std::mutex> lock(mutex_);
  const auto k = static_cast<std::int64_t>(reference.seq);
  // The parked state stays where it is while it is answered (answered() only clears the flag).
  if (const scara_msg_JointState* parked = pairing_.on_reference(k, from_msg(reference))) {
    answer_locked(*parked, pairing_.reference(k));
  }
}

void CycloneControllerNode::answer_locked(const scara_msg_JointState& state, const JointReference& reference) {
  const auto k = static_cast<std::int64_t>(state.seq);
  const double t = static_cast<double>(k) * period_s_;  // t_k = k T, as in the in-process loop
  const std::int64_t compute_start_ns = dds::monotonic_ns();
  tracking_.applied(*controller_, k - 1, applied_torque_of(state));  // tracking mode, as the Fast DDS node
  const JointVector torque = controller_->update(t, from_msg(state), reference);
  const std::int64_t compute_end_ns = dds::monotonic_ns();
  tracking_.answered(k, torque);
  ++updates_;
  // The command's seq is this controller's count of written commands: filled in when written.
  to_msg(torque, state, commands_sent_, options_.controller_id, controller_->adaptive_weight_norm(),
         compute_end_ns, command_msg_);
  command_msg_.compute_time_ns = compute_end_ns - compute_start_ns;  // measured, as the Fast DDS node does
  pairing_.answered(k);
  if (writing_) write_command_locked();
}

void CycloneControllerNode::write_command_locked() {
  command_msg_.seq = commands_sent_;
  command_msg_.send_time_ns = dds::monotonic_ns();
  dds_write(command_writer_, &command_msg_);
  const auto k = static_cast<std::int64_t>(command_msg_.state_seq);
  if (first_written_ < 0) first_written_ = k;
  last_written_ = k;
  ++commands_sent_;
  if (options_.status_every > 0 && commands_sent_ % static_cast<std::uint64_t>(options_.status_every) == 0) {
    write_status_locked(command_msg_.sim_time_s);
  }
}

void CycloneControllerNode::write_status_locked(double sim_time_s) {
  status_msg_.seq = status_seq_++;
  status_msg_.sim_time_s = sim_time_s;
  status_msg_.send_time_ns = dds::monotonic_ns();
  status_msg_.controller_id = options_.controller_id;
  status_msg_.kind = wire_kind_;
  status_msg_.states_received = pairing_.states_received();
  status_msg_.commands_sent = commands_sent_;
  status_msg_.reference_waits = pairing_.reference_waits();
  status_msg_.adaptive_weight_norm = controller_->adaptive_weight_norm();
  dds_write(status_writer_, &status_msg_);
}

void CycloneControllerNode::publish_status() {
  std::lock_guard<std::mutex> lock(mutex_);
  write_status_locked(pairing_.last_answered() < 0 ? 0.0 : static_cast<double>(pairing_.last_answered()) * period_s_);
}

std::string CycloneControllerNode::promote() {
  std::lock_guard<std::mutex> lock(mutex_);
  if (promoted_ || options_.role == Role::kActive) return "already active";
  promoted_ = true;
  promoted_after_state_ = pairing_.last_answered();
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
    what = "SHARED ownership: writing commands from state " + std::to_string(pairing_.last_answered() + 1);
  }
  // The newest computed answer has not been written by us: write it now (a lockstep plant may be
  // waiting for exactly this period; a realtime plant rejects it as stale if it was answered).
  if (pairing_.last_answered() >= 0 && last_written_ < pairing_.last_answered()) {
    write_command_locked();
    what += "; wrote the pending answer to state " + std::to_string(pairing_.last_answered());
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
                      {"states_received", pairing_.states_received()},
                      {"updates", updates_},
                      {"commands_sent", commands_sent_},
                      {"reference_waits", pairing_.reference_waits()},
                      {"last_answered_state", pairing_.last_answered()},
                      {"first_written_state", first_written_},
                      {"last_written_state", last_written_},
                      {"adaptive_weight_norm", controller_->adaptive_weight_norm()}};
  if (promoted_) s["promoted_after_state"] = promoted_after_state_;
  s["promotion_requested"] = promotion_requested_after_ >= 0;
  if (promotion_requested_after_ >= 0) s["promotion_requested_after_state"] = promotion_requested_after_;
  return s;
}

}  // namespace scara::cyclone_controller

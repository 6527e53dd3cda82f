#include "conversions.hpp"

namespace scara::cyclone_controller {

StateSample from_msg(const scara_msg_JointState& in) noexcept {
  StateSample out;
  out.period = static_cast<std::int64_t>(in.seq);
  out.send_time_ns = in.send_time_ns;
  out.state.time_s = in.sim_time_s;
  for (int j = 0; j < kJointCount; ++j) {
    out.state.position(j) = in.position[j];
    out.state.velocity(j) = in.velocity[j];
    out.applied_torque(j) = in.applied_torque[j];
  }
  return out;
}

JointReference from_msg(const scara_msg_JointReference& in) noexcept {
  JointReference out;
  out.time_s = in.sim_time_s;
  for (int j = 0; j < kJointCount; ++j) {
    out.position(j) = in.position[j];
    out.velocity(j) = in.velocity[j];
    out.acceleration(j) = in.acceleration[j];
  }
  return out;
}

void to_msg(const ControllerAnswer& answer, std::uint64_t seq, std::int32_t controller_id,
            scara_msg_TorqueCommand& out) noexcept {
  out.seq = seq;
  out.sim_time_s = answer.sim_time_s;
  out.send_time_ns = answer.computed_at_ns;
  out.state_seq = static_cast<std::uint64_t>(answer.period);
  out.state_send_time_ns = answer.state_send_time_ns;
  out.controller_id = controller_id;
  for (int j = 0; j < kJointCount; ++j) out.torque[j] = answer.torque(j);
  out.adaptive_weight_norm = answer.adaptive_weight_norm;
  out.compute_time_ns = answer.compute_time_ns;  // measured, as the Fast DDS node does
}

}  // namespace scara::cyclone_controller

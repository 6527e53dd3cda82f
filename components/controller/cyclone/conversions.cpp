#include "conversions.hpp"

namespace scara::cyclone_controller {

JointState from_msg(const scara_msg_JointState& in) noexcept {
  JointState out;
  out.time_s = in.sim_time_s;
  for (int j = 0; j < kJointCount; ++j) {
    out.position(j) = in.position[j];
    out.velocity(j) = in.velocity[j];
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

JointVector applied_torque_of(const scara_msg_JointState& in) noexcept {
  JointVector out;
  for (int j = 0; j < kJointCount; ++j) out(j) = in.applied_torque[j];
  return out;
}

void to_msg(const JointVector& torque, const scara_msg_JointState& answered, std::uint64_t seq,
            std::int32_t controller_id, double adaptive_weight_norm, std::int64_t send_time_ns,
            scara_msg_TorqueCommand& out) noexcept {
  out.seq = seq;
  out.sim_time_s = answered.sim_time_s;
  out.send_time_ns = send_time_ns;
  out.state_seq = answered.seq;
  out.state_send_time_ns = answered.send_time_ns;
  out.controller_id = controller_id;
  for (int j = 0; j < kJointCount; ++j) out.torque[j] = torque(j);
  out.adaptive_weight_norm = adaptive_weight_norm;
}

}  // namespace scara::cyclone_controller

#include "conversions.hpp"

namespace scara::controller_node {

JointState from_msg(const msg::JointState& in) noexcept {
  JointState out;
  out.time_s = in.sim_time_s();
  for (int j = 0; j < kJointCount; ++j) {
    out.position(j) = in.position()[j];
    out.velocity(j) = in.velocity()[j];
  }
  return out;
}

JointVector applied_torque_of(const msg::JointState& in) noexcept {
  JointVector out;
  for (int j = 0; j < kJointCount; ++j) out(j) = in.applied_torque()[static_cast<std::size_t>(j)];
  return out;
}

JointReference from_msg(const msg::JointReference& in) noexcept {
  JointReference out;
  out.time_s = in.sim_time_s();
  for (int j = 0; j < kJointCount; ++j) {
    out.position(j) = in.position()[j];
    out.velocity(j) = in.velocity()[j];
    out.acceleration(j) = in.acceleration()[j];
  }
  return out;
}

void to_msg(const JointVector& torque, const msg::JointState& answered, std::uint64_t seq, std::int32_t controller_id,
            double adaptive_weight_norm, std::int64_t send_time_ns, msg::TorqueCommand& out) noexcept {
  out.seq(seq);
  out.sim_time_s(answered.sim_time_s());
  out.send_time_ns(send_time_ns);
  out.state_seq(answered.seq());
  out.state_send_time_ns(answered.send_time_ns());
  out.controller_id(controller_id);
  for (int j = 0; j < kJointCount; ++j) out.torque()[j] = torque(j);
  out.adaptive_weight_norm(adaptive_weight_norm);
}

void set_compute_time(std::int64_t compute_time_ns, msg::TorqueCommand& out) noexcept {
  out.compute_time_ns(compute_time_ns);
}

}  // namespace scara::controller_node

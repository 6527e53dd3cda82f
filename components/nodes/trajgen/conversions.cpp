#include "conversions.hpp"

namespace scara::trajgen_node {

void to_msg(const JointReference& reference, std::uint64_t period, std::int64_t send_time_ns,
            msg::JointReference& out) noexcept {
  out.seq(period);
  out.sim_time_s(reference.time_s);
  out.send_time_ns(send_time_ns);
  for (int j = 0; j < kJointCount; ++j) {
    out.position()[j] = reference.position(j);
    out.velocity()[j] = reference.velocity(j);
    out.acceleration()[j] = reference.acceleration(j);
  }
}

}  // namespace scara::trajgen_node

#include "conversions.hpp"

#include <cmath>

#include "scara/dds/joint_arrays.hpp"


namespace scara::monitor_node {

JointVector position_of(const msg::JointState& state) noexcept { return dds::joints_of(state.position()); }
JointVector position_of(const msg::JointReference& reference) noexcept { return dds::joints_of(reference.position()); }

}  // namespace scara::monitor_node

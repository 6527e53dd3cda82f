#pragma once
/// The one copy of the wire's joint arrays into a core's JointVector (the IDL's double[4] fields:
/// position, velocity, torque, ...), for every node's conversions file.

#include <cstddef>

#include "scara/common/types.hpp"

namespace scara::dds {

/// `array` is any IDL double[kJointCount] (std::array<double, 4> in the generated types).
template <typename Array>
JointVector joints_of(const Array& array) noexcept {
  JointVector out;
  for (int j = 0; j < kJointCount; ++j) out(j) = array[static_cast<std::size_t>(j)];
  return out;
}

}  // namespace scara::dds

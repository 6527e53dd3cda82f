#pragma once
// The trajgen node's one place for IDL <-> core conversions.

#include <cstdint>

#include "scara/common/types.hpp"
#include "scara_msgs.h"

namespace scara::trajgen_node {

void to_msg(const JointReference& reference, std::uint64_t period, std::int64_t send_time_ns,
            msg::JointReference& out) noexcept;

}  // namespace scara::trajgen_node

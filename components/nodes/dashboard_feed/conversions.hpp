#pragma once
// The dashboard feed's one place for IDL <-> core conversions (docs/architecture.md).

#include <nlohmann/json.hpp>

#include "scara/common/types.hpp"
#include "scara/monitor/live_view.hpp"
#include "scara_msgs.h"

namespace scara::dashboard_feed {

JointVector position_of(const msg::JointState& state) noexcept;
JointVector position_of(const msg::JointReference& reference) noexcept;
JointVector torque_of(const msg::LoopDecision& decision) noexcept;

/// A bucket as the page reads it (docs/dashboard.md "Frames"): k, t, per channel [[min, max] × 4]
/// or null when no period of the bucket carried it, latency p50/p99 in µs (null: none yet).
nlohmann::json bucket_json(const LiveBucket& bucket, double period_s);
/// {"k", "t", "cause": "host" | "loop", "source": id}
nlohmann::json miss_json(const LiveMiss& miss, double period_s);

}  // namespace scara::dashboard_feed

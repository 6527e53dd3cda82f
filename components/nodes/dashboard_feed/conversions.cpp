#include "conversions.hpp"

#include "scara/dds/joint_arrays.hpp"

namespace scara::dashboard_feed {

JointVector position_of(const msg::JointState& state) noexcept { return dds::joints_of(state.position()); }
JointVector position_of(const msg::JointReference& reference) noexcept { return dds::joints_of(reference.position()); }
JointVector torque_of(const msg::LoopDecision& decision) noexcept { return dds::joints_of(decision.torque()); }

namespace {
nlohmann::json range_json(const JointRange& r) {
  if (r.count == 0) return nullptr;
  nlohmann::json out = nlohmann::json::array();
  for (int j = 0; j < kJointCount; ++j) out.push_back({r.min(j), r.max(j)});
  return out;
}
nlohmann::json micros(std::int64_t ns) { return ns < 0 ? nlohmann::json(nullptr) : nlohmann::json(static_cast<double>(ns) / 1000.0); }
}  // namespace

nlohmann::json bucket_json(const LiveBucket& b, double period_s) {
  return {{"k", b.first_period},
          {"t", static_cast<double>(b.first_period) * period_s},
          {"n", b.periods},
          {"q", range_json(b.q)},
          {"qd", range_json(b.q_desired)},
          {"e", range_json(b.error)},
          {"tau", range_json(b.torque)},
          {"latency_us", {micros(b.latency_p50_ns), micros(b.latency_p99_ns)}},
          {"missing", {b.missing_states, b.missing_references, b.missing_decisions}},
          {"active", b.active_id}};
}

nlohmann::json miss_json(const LiveMiss& m, double period_s) {
  return {{"k", m.period},
          {"t", static_cast<double>(m.period) * period_s},
          {"cause", m.cause == loop::MissCause::kHost ? "host" : "loop"},
          {"source", m.source_id}};
}

}  // namespace scara::dashboard_feed

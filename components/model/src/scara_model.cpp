#include "scara/model/scara_model.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace scara {
namespace {

struct InertiaConstants {
  double tool_inertia;     // I4 = m4 R² / 2
  double coupling;         // β = l1 l2 (m2/2 + m3 + m4)
  double shoulder_base;    // M11 without the cos q2 term
  double elbow_base;       // M22 (without drive inertia) = M12 without the cos q2 term
  double carried_mass;     // m3 + m4
};

InertiaConstants inertia_constants(const ScaraParameters& p) {
  const double a = p.link1_length;
  const double b = p.link2_length;
  const double carried = p.link3_mass + p.link4_mass;
  const double tool = 0.5 * p.link4_mass * p.tool_radius * p.tool_radius;
  InertiaConstants k{};
  k.tool_inertia = tool;
  k.coupling = a * b * (0.5 * p.link2_mass + carried);
  k.shoulder_base = p.link1_mass * a * a / 3.0 + p.link2_mass * (a * a + b * b / 3.0) +
                    carried * (a * a + b * b) + tool;
  k.elbow_base = p.link2_mass * b * b / 3.0 + carried * b * b + tool;
  k.carried_mass = carried;
  return k;
}

}  // namespace

std::optional<std::string> validate(const ScaraParameters& p) {
  const auto positive = [](double value) { return std::isfinite(value) && value > 0.0; };
  if (!positive(p.link1_mass) || !positive(p.link2_mass) || !positive(p.link3_mass) ||
      !positive(p.link4_mass)) {
    return "every link mass must be finite and > 0";
  }
  if (!positive(p.link1_length) || !positive(p.link2_length)) {
    return "link lengths must be finite and > 0";
  }
  if (!std::isfinite(p.tool_radius) || p.tool_radius < 0.0) return "tool radius must be >= 0";
  if (p.tool_radius == 0.0 && !(p.drive_inertia(3) > 0.0)) {
    return "joint 4 needs inertia: a tool radius > 0 or a joint-4 drive inertia > 0 (else M is singular)";
  }
  if (!std::isfinite(p.gravity) || p.gravity < 0.0) return "gravity must be finite and >= 0";
  if (!std::isfinite(p.base_height)) return "base height must be finite";
  for (int j = 0; j < kJointCount; ++j) {
    if (!std::isfinite(p.drive_inertia(j)) || p.drive_inertia(j) < 0.0) {
      return "drive inertia must be finite and >= 0 on every joint";
    }
  }
  return std::nullopt;
}

JointMatrix mass_matrix(const ScaraParameters& p, const JointVector& q) {
  const InertiaConstants k = inertia_constants(p);
  const double cos_elbow = std::cos(q(1));
  JointMatrix m = JointMatrix::Zero();
  m(0, 0) = k.shoulder_base + 2.0 * k.coupling * cos_elbow;
  m(0, 1) = m(1, 0) = k.elbow_base + k.coupling * cos_elbow;
  m(1, 1) = k.elbow_base;
  m(2, 2) = k.carried_mass;
  m(0, 3) = m(3, 0) = -k.tool_inertia;
  m(1, 3) = m(3, 1) = -k.tool_inertia;
  m(3, 3) = k.tool_inertia;
  m.diagonal() += p.drive_inertia;
  return m;
}

JointMatrix coriolis_matrix(const ScaraParameters& p, const JointVector& q, const JointVector& qd) {
  const double h = inertia_constants(p).coupling * std::sin(q(1));
  JointMatrix c = JointMatrix::Zero();
  c(0, 0) = -h * qd(1);
  c(0, 1) = -h * (qd(0) + qd(1));
  c(1, 0) = h * qd(0);
  return c;
}

JointVector gravity_vector(const ScaraParameters& p) {
  JointVector g = JointVector::Zero();
  g(2) = -(p.link3_mass + p.link4_mass) * p.gravity;
  return g;
}

double mechanical_energy(const ScaraParameters& p, const JointVector& q, const JointVector& qd) {
  const double kinetic = 0.5 * qd.dot(mass_matrix(p, q) * qd);
  const double potential = -(p.link3_mass + p.link4_mass) * p.gravity * q(2);
  return kinetic + potential;
}

ToolPose forward_kinematics(const ScaraParameters& p, const JointVector& q) {
  ToolPose pose;
  pose.x = p.link2_length * std::cos(q(0) + q(1)) + p.link1_length * std::cos(q(0));
  pose.y = p.link2_length * std::sin(q(0) + q(1)) + p.link1_length * std::sin(q(0));
  pose.z = p.base_height - q(2);
  pose.yaw = q(0) + q(1) - q(3);
  return pose;
}

JointVector inverse_kinematics(const ScaraParameters& p, const ToolPose& pose, ElbowBranch branch) {
  const double a = p.link1_length;
  const double b = p.link2_length;
  const double r_squared = pose.x * pose.x + pose.y * pose.y;
  const double r = std::sqrt(r_squared);
  const double reach_min = std::abs(a - b);
  const double reach_max = a + b;
  // Tolerance for poses computed from FK of a boundary configuration.
  constexpr double kSlack = 1e-12;
  if (!std::isfinite(r) || !std::isfinite(pose.z) || !std::isfinite(pose.yaw) ||
      r < reach_min - kSlack || r > reach_max + kSlack) {
    std::ostringstream message;
    message << "inverse kinematics: pose (x=" << pose.x << ", y=" << pose.y << ", z=" << pose.z
            << ", yaw=" << pose.yaw << ") is unreachable: the radius sqrt(x^2+y^2) = " << r
            << " m must lie in [|l1 - l2|, l1 + l2] = [" << reach_min << ", " << reach_max
            << "] m and every coordinate must be finite";
    throw std::domain_error(message.str());
  }
  // Eq. 6 via the law of cosines: cos q2 = (r² − l1² − l2²) / (2 l1 l2); the ± picks the elbow.
  double cos_elbow = (r_squared - a * a - b * b) / (2.0 * a * b);
  cos_elbow = std::clamp(cos_elbow, -1.0, 1.0);
  const double sin_elbow_magnitude = std::sqrt(std::max(0.0, 1.0 - cos_elbow * cos_elbow));
  const double sin_elbow = branch == ElbowBranch::kPositive ? sin_elbow_magnitude : -sin_elbow_magnitude;
  JointVector q;
  q(1) = std::atan2(sin_elbow, cos_elbow);
  // Eq. 7: q1 = atan2(y, x) − atan2(l2 sin q2, l1 + l2 cos q2).
  q(0) = std::atan2(pose.y, pose.x) - std::atan2(b * sin_elbow, a + b * cos_elbow);
  q(2) = p.base_height - pose.z;  // eq. 8
  q(3) = q(0) + q(1) - pose.yaw;  // eq. 9
  return q;
}

}  // namespace scara

#pragma once
// SCARA kinematics and rigid-body dynamics (paper eqs. 2, 6–10), derived consistently.
//
// Bodies (paper's simulation section and its inertia list):
//   link 1: uniform rod, mass m1, length l1, turning about joint 1's vertical axis;
//   link 2: uniform rod, mass m2, length l2, turning about joint 2 at the tip of link 1;
//   link 3: the vertical shaft, mass m3, at the tip of link 2, sliding by d3 (joint 3);
//   link 4: the tool, mass m4, a cylinder of radius R on the shaft, Izz4 = m4 R²/2.
// Table 1 puts α3 = 180°, so the tool's absolute yaw is q1 + q2 − q4 (eq. 2: T11 = cos(θ1+θ2−θ4))
// and joint 3 moves the tool downwards: z = d1 − d3.
//
// Kinetic energy, with a = l1, b = l2, m34 = m3 + m4, I4 = m4 R²/2 and J_i the drive inertia:
//   T = ½ (m1 a²/3) q̇1²
//     + ½ m2 [a² q̇1² + (b²/3)(q̇1+q̇2)² + a b cos q2 q̇1 (q̇1+q̇2)]
//     + ½ m34 [a² q̇1² + b² (q̇1+q̇2)² + 2 a b cos q2 q̇1 (q̇1+q̇2) + q̇3²]
//     + ½ I4 (q̇1 + q̇2 − q̇4)² + ½ Σ J_i q̇i²
// Potential energy V = −m34 g q3 (d3 points down), so G = [0, 0, −m34 g, 0]ᵀ as printed.
//
// Hence, with β = a b (m2/2 + m34):
//   M11 = m1 a²/3 + m2 (a² + b²/3) + m34 (a² + b²) + I4 + 2 β cos q2 + J1
//   M12 = m2 b²/3 + m34 b² + I4 + β cos q2          M22 = m2 b²/3 + m34 b² + I4 + J2
//   M14 = M24 = −I4        M44 = I4 + J4           M33 = m34 + J3
// The printed H11, H12 and H22 differ from this (l3 for l2, m2 l2 for m2 l2², R²/4): typos
// that break M's symmetry with the derivation; docs/model.md lists them. C is built from the
// Christoffel symbols of M, so Ṁ − 2C is skew-symmetric:
//   C11 = −β sin q2 q̇2,  C12 = −β sin q2 (q̇1 + q̇2),  C21 = β sin q2 q̇1, all others 0.

#include <optional>
#include <string>

#include "scara/common/types.hpp"

namespace scara {

// Read-only physical parameters of the arm. Units: kg, m, kg·m², m/s².
struct ScaraParameters {
  double link1_mass = 10.0;    // m1
  double link2_mass = 5.0;     // m2
  double link3_mass = 3.0;     // m3 (shaft)
  double link4_mass = 3.0;     // m4 (tool)
  double link1_length = 0.20;  // l1
  double link2_length = 0.25;  // l2
  double tool_radius = 0.03;   // R, the paper's "r = 30 mm"
  double base_height = 0.0;    // d1 of Table 1: tool height when d3 = 0
  double gravity = 9.81;       // g
  // Per-joint drive (rotor) inertia reflected to the joint, added to M's diagonal.
  JointVector drive_inertia = JointVector::Zero();
};

// Validates physical plausibility; returns an explanation of the first violated rule.
std::optional<std::string> validate(const ScaraParameters& parameters);

// ---- Dynamics, eq. 10: τ = M(q) q̈ + C(q, q̇) q̇ + G(q) ----
JointMatrix mass_matrix(const ScaraParameters& parameters, const JointVector& position);
JointMatrix coriolis_matrix(const ScaraParameters& parameters, const JointVector& position,
                            const JointVector& velocity);
JointVector gravity_vector(const ScaraParameters& parameters);
// Total mechanical energy T + V (for energy-conservation tests).
double mechanical_energy(const ScaraParameters& parameters, const JointVector& position,
                         const JointVector& velocity);

// ---- Kinematics, eq. 2 ----
struct ToolPose {
  double x = 0.0;    // T14 [m]
  double y = 0.0;    // T24 [m]
  double z = 0.0;    // d1 − d3 [m]
  double yaw = 0.0;  // q1 + q2 − q4 [rad]; T11 = cos(yaw), T21 = sin(yaw)
};

ToolPose forward_kinematics(const ScaraParameters& parameters, const JointVector& position);

enum class ElbowBranch { kPositive, kNegative };  // sign of sin q2 (the ± of eq. 6)

// Eqs. 6–9, written with atan2. Throws std::domain_error naming the pose and the workspace
// annulus |l1 − l2| ≤ √(x² + y²) ≤ l1 + l2 when the pose is unreachable.
JointVector inverse_kinematics(const ScaraParameters& parameters, const ToolPose& pose,
                               ElbowBranch branch);

}  // namespace scara

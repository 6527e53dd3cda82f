#pragma once
// Core value types shared by every component. Eigen only: no middleware, no logging.
//
// Joint order and units follow the paper's Table 1: joint 1 (shoulder, rad), joint 2 (elbow,
// rad), joint 3 (vertical prismatic stroke d3, m, positive downwards), joint 4 (wrist, rad).
// Generalised forces are N·m for the revolute joints and N for joint 3.

#include <Eigen/Core>

namespace scara {

inline constexpr int kJointCount = 4;

using JointVector = Eigen::Matrix<double, kJointCount, 1>;
using JointMatrix = Eigen::Matrix<double, kJointCount, kJointCount>;

// Measured state of the arm at one sampling instant.
struct JointState {
  double time_s = 0.0;                          // simulated time of the sample
  JointVector position = JointVector::Zero();   // q  [rad, rad, m, rad]
  JointVector velocity = JointVector::Zero();   // q̇  [rad/s, rad/s, m/s, rad/s]
};

// Desired trajectory x_1d and its derivatives at one instant.
struct JointReference {
  double time_s = 0.0;
  JointVector position = JointVector::Zero();      // x_1d
  JointVector velocity = JointVector::Zero();      // ẋ_1d
  JointVector acceleration = JointVector::Zero();  // ẍ_1d
};

}  // namespace scara

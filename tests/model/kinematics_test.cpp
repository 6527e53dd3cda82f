// Kinematics of the SCARA model (paper eqs. 2 and 6–9): FK∘IK and IK∘FK round trips,
// elbow-branch selection, workspace rejection and the workspace boundary.

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "model_test_support.hpp"
#include "scara/model/scara_model.hpp"

namespace scara {
namespace {

using test::angle_difference;
using test::kPi;
using test::kTwoPi;

constexpr double kTolerance = 1e-9;
constexpr int kRandomPoses = 500;

ToolPose pose_at(double radius, double bearing, double z, double yaw) {
  return ToolPose{radius * std::cos(bearing), radius * std::sin(bearing), z, yaw};
}

void expect_pose_near(const ToolPose& actual, const ToolPose& expected, double tolerance,
                      const std::string& context) {
  EXPECT_NEAR(actual.x, expected.x, tolerance) << context;
  EXPECT_NEAR(actual.y, expected.y, tolerance) << context;
  EXPECT_NEAR(actual.z, expected.z, tolerance) << context;
  EXPECT_NEAR(angle_difference(actual.yaw, expected.yaw), 0.0, tolerance) << context;
}

std::string describe(const ToolPose& pose) {
  std::ostringstream text;
  text.precision(17);
  text << "pose (x=" << pose.x << ", y=" << pose.y << ", z=" << pose.z << ", yaw=" << pose.yaw
       << ")";
  return text.str();
}

std::string describe(const JointVector& q) {
  std::ostringstream text;
  text.precision(17);
  text << "q = [" << q.transpose() << "]";
  return text.str();
}

// The message of the std::domain_error thrown by inverse_kinematics, or "" if none was thrown.
std::string inverse_kinematics_error(const ToolPose& pose, ElbowBranch branch) {
  try {
    (void)inverse_kinematics(test::paper_parameters(), pose, branch);
  } catch (const std::domain_error& error) {
    return error.what();
  }
  return "";
}

TEST(ScaraKinematics, ForwardOfInverseReproducesRandomReachablePosesOnBothElbowBranches) {
  const ScaraParameters p = test::paper_parameters();
  const double reach_min = std::abs(p.link1_length - p.link2_length);
  const double reach_max = p.link1_length + p.link2_length;
  test::StateSampler sampler(20240611);
  for (int i = 0; i < kRandomPoses; ++i) {
    // Yaw beyond ±π so that the comparison has to be modulo 2π.
    const ToolPose target = pose_at(sampler.uniform(reach_min, reach_max),
                                    sampler.uniform(-kPi, kPi), sampler.uniform(-0.5, 0.5),
                                    sampler.uniform(-3.0 * kPi, 3.0 * kPi));
    for (const ElbowBranch branch : {ElbowBranch::kPositive, ElbowBranch::kNegative}) {
      const JointVector q = inverse_kinematics(p, target, branch);
      const std::string context = describe(target) + (branch == ElbowBranch::kPositive
                                                          ? " on the positive elbow branch"
                                                          : " on the negative elbow branch");
      expect_pose_near(forward_kinematics(p, q), target, kTolerance, context);
    }
  }
}

TEST(ScaraKinematics, ElbowBranchSelectsTheSignOfSinQ2AndTheTwoBranchesAreDistinct) {
  const ScaraParameters p = test::paper_parameters();
  test::StateSampler sampler(7);
  for (int i = 0; i < kRandomPoses; ++i) {
    // Strictly inside the annulus, where the two elbow solutions differ.
    const ToolPose target =
        pose_at(sampler.uniform(0.06, 0.44), sampler.uniform(-kPi, kPi), 0.0, 0.0);
    const JointVector up = inverse_kinematics(p, target, ElbowBranch::kPositive);
    const JointVector down = inverse_kinematics(p, target, ElbowBranch::kNegative);
    EXPECT_GT(std::sin(up(1)), 0.0) << describe(target);
    EXPECT_LT(std::sin(down(1)), 0.0) << describe(target);
    // Mirror images about the line from the base to the tool: q2 flips sign.
    EXPECT_NEAR(angle_difference(up(1), -down(1)), 0.0, kTolerance) << describe(target);
  }
}

TEST(ScaraKinematics, InverseOfForwardRecoversRandomJointPositionsModuloTwoPi) {
  const ScaraParameters p = test::paper_parameters();
  test::StateSampler sampler(99);
  int checked = 0;
  while (checked < kRandomPoses) {
    const JointVector q = sampler.position();
    // Away from the stretched / folded singularity, where q2's branch is ill-defined.
    if (std::abs(std::sin(q(1))) < 0.05) continue;
    ++checked;
    const ElbowBranch branch = std::sin(q(1)) > 0.0 ? ElbowBranch::kPositive
                                                    : ElbowBranch::kNegative;
    const JointVector recovered = inverse_kinematics(p, forward_kinematics(p, q), branch);
    const std::string context = describe(q) + " recovered as " + describe(recovered);
    EXPECT_NEAR(angle_difference(recovered(0), q(0)), 0.0, kTolerance) << context;
    EXPECT_NEAR(angle_difference(recovered(1), q(1)), 0.0, kTolerance) << context;
    EXPECT_NEAR(recovered(2), q(2), kTolerance) << context;
    EXPECT_NEAR(angle_difference(recovered(3), q(3)), 0.0, kTolerance) << context;
  }
}

TEST(ScaraKinematics, ForwardKinematicsFollowsEquationTwo) {
  // Hand-evaluated configurations of eq. 2 with l1 = 0.2, l2 = 0.25, d1 = 0.4.
  ScaraParameters p = test::paper_parameters();
  p.base_height = 0.4;
  JointVector q;
  q << kPi / 2.0, -kPi / 2.0, 0.1, 0.3;  // link 1 along +y, link 2 along +x
  ToolPose pose = forward_kinematics(p, q);
  expect_pose_near(pose, ToolPose{0.25, 0.2, 0.3, -0.3}, 1e-15, describe(q));
  q << 0.0, 0.0, -0.05, kPi;  // stretched along +x, tool raised above d1
  pose = forward_kinematics(p, q);
  expect_pose_near(pose, ToolPose{0.45, 0.0, 0.45, -kPi}, 1e-15, describe(q));
}

TEST(ScaraKinematics, PosesBeyondTheOuterRadiusThrowNamingTheRadiusAndTheRule) {
  const std::vector<ToolPose> too_far = {
      {0.3, 0.4, 0.0, 0.0},             // radius 0.5
      {-0.46, 0.0, 0.1, 1.0},           // radius 0.46
      {0.0, 0.45 + 1e-9, 0.0, 0.0},     // just outside l1 + l2, beyond the rounding slack
  };
  for (const ToolPose& pose : too_far) {
    for (const ElbowBranch branch : {ElbowBranch::kPositive, ElbowBranch::kNegative}) {
      EXPECT_THROW((void)inverse_kinematics(test::paper_parameters(), pose, branch),
                   std::domain_error)
          << describe(pose);
      const std::string message = inverse_kinematics_error(pose, branch);
      std::ostringstream radius;
      radius << std::hypot(pose.x, pose.y);
      EXPECT_NE(message.find("radius"), std::string::npos) << message;
      EXPECT_NE(message.find("= " + radius.str() + " m"), std::string::npos)
          << "the message should give the radius " << radius.str() << ": " << message;
      EXPECT_NE(message.find("[|l1 - l2|, l1 + l2] = [0.05, 0.45]"), std::string::npos)
          << "the message should state the workspace rule: " << message;
    }
  }
}

TEST(ScaraKinematics, PosesInsideTheInnerRadiusThrowNamingTheRadiusAndTheRule) {
  const std::vector<ToolPose> too_close = {
      {0.0, 0.0, 0.0, 0.0},            // on the base axis
      {0.01, 0.02, 0.0, 0.0},          // radius ≈ 0.0224
      {0.05 - 1e-9, 0.0, 0.0, 0.0},    // just inside |l1 − l2|
  };
  for (const ToolPose& pose : too_close) {
    for (const ElbowBranch branch : {ElbowBranch::kPositive, ElbowBranch::kNegative}) {
      const std::string message = inverse_kinematics_error(pose, branch);
      ASSERT_FALSE(message.empty()) << describe(pose) << " should be rejected";
      std::ostringstream radius;
      radius << std::hypot(pose.x, pose.y);
      EXPECT_NE(message.find("= " + radius.str() + " m"), std::string::npos)
          << "the message should give the radius " << radius.str() << ": " << message;
      EXPECT_NE(message.find("[|l1 - l2|, l1 + l2] = [0.05, 0.45]"), std::string::npos)
          << message;
    }
  }
}

TEST(ScaraKinematics, NonFiniteCoordinatesThrowDomainError) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  const std::vector<ToolPose> invalid = {
      {nan, 0.3, 0.0, 0.0}, {0.3, nan, 0.0, 0.0}, {0.3, 0.1, nan, 0.0},
      {0.3, 0.1, 0.0, nan}, {inf, 0.0, 0.0, 0.0}, {0.3, 0.1, -inf, 0.0},
  };
  for (const ToolPose& pose : invalid) {
    for (const ElbowBranch branch : {ElbowBranch::kPositive, ElbowBranch::kNegative}) {
      const std::string message = inverse_kinematics_error(pose, branch);
      ASSERT_FALSE(message.empty()) << describe(pose) << " should be rejected";
      EXPECT_NE(message.find("radius"), std::string::npos) << message;
      EXPECT_NE(message.find("must be finite"), std::string::npos) << message;
    }
  }
}

TEST(ScaraKinematics, FullyStretchedPosesOnTheOuterBoundaryAreSolved) {
  const ScaraParameters p = test::paper_parameters();
  const double reach_max = p.link1_length + p.link2_length;
  for (int i = 0; i < 36; ++i) {
    const double bearing = -kPi + kTwoPi * i / 36.0;
    // Both the analytic boundary pose and the FK image of the stretched arm (q2 = 0),
    // whose radius may round to slightly above l1 + l2.
    JointVector stretched;
    stretched << bearing, 0.0, 0.12, 0.7;
    const std::vector<ToolPose> poses = {pose_at(reach_max, bearing, 0.12, bearing - 0.7),
                                         forward_kinematics(p, stretched)};
    for (const ToolPose& pose : poses) {
      for (const ElbowBranch branch : {ElbowBranch::kPositive, ElbowBranch::kNegative}) {
        JointVector q;
        ASSERT_NO_THROW(q = inverse_kinematics(p, pose, branch)) << describe(pose);
        // On the boundary the radius fixes cos q2 = 1 only to rounding: q2 = O(√ε).
        EXPECT_NEAR(angle_difference(q(1), 0.0), 0.0, 1e-7) << describe(pose);
        EXPECT_NEAR(angle_difference(q(0), bearing), 0.0, 1e-7) << describe(pose);
        EXPECT_NEAR(angle_difference(q(3), 0.7), 0.0, 1e-7) << describe(pose);
        expect_pose_near(forward_kinematics(p, q), pose, kTolerance, describe(pose));
      }
    }
  }
}

TEST(ScaraKinematics, FullyFoldedPosesOnTheInnerBoundaryAreSolved) {
  const ScaraParameters p = test::paper_parameters();
  for (int i = 0; i < 36; ++i) {
    const double bearing = -kPi + kTwoPi * i / 36.0;
    JointVector folded;  // q2 = π: link 2 lies back over link 1; l2 > l1, so the tool is at
    folded << bearing + kPi, kPi, 0.0, 0.0;  // radius l2 − l1 on the side of `bearing`.
    const std::vector<ToolPose> poses = {pose_at(0.05, bearing, 0.0, bearing + kTwoPi),
                                         forward_kinematics(p, folded)};
    for (const ToolPose& pose : poses) {
      for (const ElbowBranch branch : {ElbowBranch::kPositive, ElbowBranch::kNegative}) {
        JointVector q;
        ASSERT_NO_THROW(q = inverse_kinematics(p, pose, branch)) << describe(pose);
        EXPECT_NEAR(angle_difference(q(1), kPi), 0.0, 1e-7) << describe(pose);
        expect_pose_near(forward_kinematics(p, q), pose, kTolerance, describe(pose));
      }
    }
  }
}

}  // namespace
}  // namespace scara

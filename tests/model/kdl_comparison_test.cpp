// Cross-check of the SCARA model against Orocos KDL, which computes the same quantities by
// entirely different means (composite-rigid-body and recursive Newton–Euler algorithms on a
// kinematic chain of 6D rigid-body inertias).
//
// The chain, as the paper describes the arm (Table 1, simulation section):
//   base       fixed, lifted by d1 (the model's base_height)
//   joint 1    RotZ at the base;   link 1: uniform rod m1, l1 along x, Iyy = Izz = m1 l1²/12
//   joint 2    RotZ at link 1's tip; link 2: uniform rod m2, l2 likewise
//   joint 3    prismatic along −z at link 2's tip (d3 > 0 lowers the tool); link 3: point mass m3
//   joint 4    revolute about −z (α3 = 180°: yaw = q1 + q2 − q4); link 4: cylinder m4, Izz = m4 R²/2
//   flange     fixed Rot(x, π): the tool frame of eq. 2, whose z axis points down (T33 = −1)
// KDL expresses a segment's inertia in the segment's tip frame, so a rod's centre of mass is
// at (−l/2, 0, 0) there (the paper's r̄_i = [−l_i/2, 0, 0]ᵀ).

#include <gtest/gtest.h>

#include <kdl/chain.hpp>
#include <kdl/chaindynparam.hpp>
#include <kdl/chainfksolverpos_recursive.hpp>
#include <kdl/chainidsolver_recursive_newton_euler.hpp>
#include <kdl/frames.hpp>
#include <kdl/jntarray.hpp>
#include <kdl/jntspaceinertiamatrix.hpp>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <sstream>
#include <string>

#include "model_test_support.hpp"
#include "scara/model/scara_model.hpp"

namespace scara {
namespace {

constexpr int kRandomStates = 100;
constexpr double kTolerance = 1e-9;
constexpr double kToolLength = 0.10;  // only enters link 4's Ixx, Iyy, which no joint excites

KDL::Chain build_chain(const ScaraParameters& p) {
  using KDL::Frame;
  using KDL::Joint;
  using KDL::RigidBodyInertia;
  using KDL::RotationalInertia;
  using KDL::Segment;
  using KDL::Vector;
  const double a = p.link1_length;
  const double b = p.link2_length;
  const double rod1 = p.link1_mass * a * a / 12.0;
  const double rod2 = p.link2_mass * b * b / 12.0;
  const double r = p.tool_radius;
  const double tool_axial = 0.5 * p.link4_mass * r * r;
  const double tool_transverse = p.link4_mass * (3.0 * r * r + kToolLength * kToolLength) / 12.0;
  const Vector down(0.0, 0.0, -1.0);

  KDL::Chain chain;
  chain.addSegment(Segment("base", Joint("base_mount", Joint::Fixed),
                           Frame(Vector(0.0, 0.0, p.base_height))));
  chain.addSegment(Segment("link1", Joint("joint1", Joint::RotZ, 1.0, 0.0, p.drive_inertia(0)),
                           Frame(Vector(a, 0.0, 0.0)),
                           RigidBodyInertia(p.link1_mass, Vector(-0.5 * a, 0.0, 0.0),
                                            RotationalInertia(0.0, rod1, rod1))));
  chain.addSegment(Segment("link2", Joint("joint2", Joint::RotZ, 1.0, 0.0, p.drive_inertia(1)),
                           Frame(Vector(b, 0.0, 0.0)),
                           RigidBodyInertia(p.link2_mass, Vector(-0.5 * b, 0.0, 0.0),
                                            RotationalInertia(0.0, rod2, rod2))));
  chain.addSegment(Segment("link3",
                           Joint("joint3", Vector::Zero(), down, Joint::TransAxis, 1.0, 0.0,
                                 p.drive_inertia(2)),
                           Frame::Identity(), RigidBodyInertia(p.link3_mass)));
  chain.addSegment(Segment("link4",
                           Joint("joint4", Vector::Zero(), down, Joint::RotAxis, 1.0, 0.0,
                                 p.drive_inertia(3)),
                           Frame::Identity(),
                           RigidBodyInertia(p.link4_mass, Vector::Zero(),
                                            RotationalInertia(tool_transverse, tool_transverse,
                                                              tool_axial))));
  chain.addSegment(Segment("flange", Joint("tool_frame", Joint::Fixed),
                           Frame(KDL::Rotation::RotX(test::kPi))));
  return chain;
}

KDL::JntArray to_kdl(const JointVector& v) {
  KDL::JntArray out(kJointCount);
  out.data = v;
  return out;
}

JointVector from_kdl(const KDL::JntArray& v) { return v.data.head<kJointCount>(); }

std::string describe(const JointVector& q, const JointVector& qd) {
  std::ostringstream text;
  text.precision(17);
  text << "q = [" << q.transpose() << "], qd = [" << qd.transpose() << "]";
  return text.str();
}

// Largest discrepancy seen by a test, printed so that the margin to the tolerance is visible.
void report(const std::string& what, double discrepancy) {
  std::cout << "[ max discrepancy ] " << what << ": " << discrepancy << '\n';
  ::testing::Test::RecordProperty("max_discrepancy", test::format_number(discrepancy));
}

struct KdlArm {
  explicit KdlArm(const ScaraParameters& p)
      : chain(build_chain(p)),
        dynamics(chain, KDL::Vector(0.0, 0.0, -p.gravity)),
        fk(chain),
        rne(chain, KDL::Vector(0.0, 0.0, -p.gravity)) {}

  JointMatrix mass(const JointVector& q) {
    KDL::JntSpaceInertiaMatrix h(kJointCount);
    EXPECT_GE(dynamics.JntToMass(to_kdl(q), h), 0);
    return h.data;
  }
  JointVector coriolis(const JointVector& q, const JointVector& qd) {
    KDL::JntArray out(kJointCount);
    EXPECT_GE(dynamics.JntToCoriolis(to_kdl(q), to_kdl(qd), out), 0);
    return from_kdl(out);
  }
  JointVector gravity(const JointVector& q) {
    KDL::JntArray out(kJointCount);
    EXPECT_GE(dynamics.JntToGravity(to_kdl(q), out), 0);
    return from_kdl(out);
  }
  JointVector inverse_dynamics(const JointVector& q, const JointVector& qd,
                               const JointVector& qdd) {
    KDL::JntArray out(kJointCount);
    const KDL::Wrenches no_external_wrench(chain.getNrOfSegments(), KDL::Wrench::Zero());
    EXPECT_GE(rne.CartToJnt(to_kdl(q), to_kdl(qd), to_kdl(qdd), no_external_wrench, out), 0);
    return from_kdl(out);
  }
  KDL::Frame tool_frame(const JointVector& q) {
    KDL::Frame frame;
    EXPECT_GE(fk.JntToCart(to_kdl(q), frame), 0);
    return frame;
  }

  KDL::Chain chain;
  KDL::ChainDynParam dynamics;
  KDL::ChainFkSolverPos_recursive fk;
  KDL::ChainIdSolver_RNE rne;
};

TEST(ScaraModelVersusKdl, ChainHasTheFourJointsOfTable1) {
  const KDL::Chain chain = build_chain(test::paper_parameters());
  EXPECT_EQ(chain.getNrOfJoints(), static_cast<unsigned int>(kJointCount));
}

TEST(ScaraModelVersusKdl, ForwardKinematicsMatchesKdlChainAndTheToolFrameOfEquationTwo) {
  ScaraParameters p = test::paper_parameters();
  p.base_height = 0.4;
  KdlArm kdl(p);
  test::StateSampler sampler(101);
  double worst = 0.0;
  for (int i = 0; i < kRandomStates; ++i) {
    const JointVector q = sampler.position();
    const ToolPose pose = forward_kinematics(p, q);
    const KDL::Frame frame = kdl.tool_frame(q);
    const double c = std::cos(pose.yaw);
    const double s = std::sin(pose.yaw);
    // Eq. 2: T = [[c, s, 0, x], [s, −c, 0, y], [0, 0, −1, d1 − d3]] with c, s of q1 + q2 − q4.
    const double expected_rotation[3][3] = {{c, s, 0.0}, {s, -c, 0.0}, {0.0, 0.0, -1.0}};
    double discrepancy = std::max({std::abs(frame.p.x() - pose.x), std::abs(frame.p.y() - pose.y),
                                   std::abs(frame.p.z() - pose.z)});
    for (int row = 0; row < 3; ++row) {
      for (int col = 0; col < 3; ++col) {
        discrepancy =
            std::max(discrepancy, std::abs(frame.M(row, col) - expected_rotation[row][col]));
      }
    }
    EXPECT_LT(discrepancy, kTolerance) << describe(q, JointVector::Zero());
    worst = std::max(worst, discrepancy);
  }
  report("forward kinematics", worst);
}

TEST(ScaraModelVersusKdl, MassMatrixMatchesKdlJntToMass) {
  const ScaraParameters p = test::paper_parameters();
  KdlArm kdl(p);
  test::StateSampler sampler(102);
  double worst = 0.0;
  for (int i = 0; i < kRandomStates; ++i) {
    const JointVector q = sampler.position();
    const JointMatrix expected = kdl.mass(q);
    const JointMatrix actual = mass_matrix(p, q);
    const double discrepancy = (actual - expected).cwiseAbs().maxCoeff();
    EXPECT_LT(discrepancy, kTolerance) << describe(q, JointVector::Zero()) << "\nmodel:\n"
                                       << actual << "\nKDL:\n"
                                       << expected;
    worst = std::max(worst, discrepancy);
  }
  report("M", worst);
}

TEST(ScaraModelVersusKdl, CoriolisTorqueMatchesKdlJntToCoriolis) {
  const ScaraParameters p = test::paper_parameters();
  KdlArm kdl(p);
  test::StateSampler sampler(103);
  double worst = 0.0;
  for (int i = 0; i < kRandomStates; ++i) {
    const JointVector q = sampler.position();
    const JointVector qd = sampler.velocity();
    const JointVector expected = kdl.coriolis(q, qd);
    const JointVector actual = coriolis_matrix(p, q, qd) * qd;
    const double discrepancy = (actual - expected).cwiseAbs().maxCoeff();
    EXPECT_LT(discrepancy, kTolerance) << describe(q, qd) << "\nmodel: " << actual.transpose()
                                       << "\nKDL:   " << expected.transpose();
    worst = std::max(worst, discrepancy);
  }
  report("C qd", worst);
}

TEST(ScaraModelVersusKdl, GravityVectorMatchesKdlJntToGravity) {
  const ScaraParameters p = test::paper_parameters();
  KdlArm kdl(p);
  test::StateSampler sampler(104);
  double worst = 0.0;
  for (int i = 0; i < kRandomStates; ++i) {
    const JointVector q = sampler.position();
    const JointVector expected = kdl.gravity(q);
    const JointVector actual = gravity_vector(p);
    const double discrepancy = (actual - expected).cwiseAbs().maxCoeff();
    EXPECT_LT(discrepancy, kTolerance) << describe(q, JointVector::Zero())
                                       << "\nmodel: " << actual.transpose()
                                       << "\nKDL:   " << expected.transpose();
    worst = std::max(worst, discrepancy);
  }
  report("G", worst);
}

TEST(ScaraModelVersusKdl, InverseDynamicsMatchesKdlRecursiveNewtonEuler) {
  // τ = M q̈ + C q̇ + G against KDL's RNE, which uses neither M nor C explicitly.
  const ScaraParameters p = test::paper_parameters();
  KdlArm kdl(p);
  test::StateSampler sampler(105);
  double worst = 0.0;
  for (int i = 0; i < kRandomStates; ++i) {
    const JointVector q = sampler.position();
    const JointVector qd = sampler.velocity();
    const JointVector qdd = sampler.acceleration();
    const JointVector expected = kdl.inverse_dynamics(q, qd, qdd);
    const JointVector actual =
        mass_matrix(p, q) * qdd + coriolis_matrix(p, q, qd) * qd + gravity_vector(p);
    const double discrepancy = (actual - expected).cwiseAbs().maxCoeff();
    EXPECT_LT(discrepancy, kTolerance) << describe(q, qd);
    worst = std::max(worst, discrepancy);
  }
  report("inverse dynamics (RNE)", worst);
}

TEST(ScaraModelVersusKdl, DriveInertiaMatchesKdlJointInertia) {
  // KDL 1.5's ChainDynParam::JntToMass adds Joint::getInertia() to H's diagonal, the same
  // reflected-rotor model as ScaraParameters::drive_inertia. The first check pins that
  // assumption down, so that a KDL which ignored joint inertia fails here rather than making
  // the comparison below vacuous.
  test::StateSampler sampler(106);
  double worst = 0.0;
  for (int i = 0; i < kRandomStates; ++i) {
    const ScaraParameters rigid = test::paper_parameters();
    ScaraParameters p = rigid;
    p.drive_inertia = sampler.drive_inertia();
    KdlArm kdl_rigid(rigid);
    KdlArm kdl(p);
    const JointVector q = sampler.position();
    const JointMatrix expected = kdl.mass(q);
    const JointMatrix kdl_added = expected - kdl_rigid.mass(q);
    const JointMatrix drives = p.drive_inertia.asDiagonal();
    ASSERT_LT((kdl_added - drives).cwiseAbs().maxCoeff(), kTolerance)
        << "this KDL does not add joint inertia to JntToMass as diag(J)";
    const double discrepancy = (mass_matrix(p, q) - expected).cwiseAbs().maxCoeff();
    EXPECT_LT(discrepancy, kTolerance) << describe(q, JointVector::Zero());
    worst = std::max(worst, discrepancy);
  }
  report("M with drive inertia", worst);
}

}  // namespace
}  // namespace scara

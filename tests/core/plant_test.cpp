#include <cmath>

#include <gtest/gtest.h>

#include "scara/plant/plant.hpp"
#include "test_support.hpp"

namespace scara {
namespace {

constexpr double kPeriod = 0.001;

PlantParameters quiet_plant() {
  PlantParameters p;
  p.uncertainty.enabled = false;
  p.model.drive_inertia(3) = 0.05;
  return p;
}

JointVector holding_torque(const PlantParameters& p) { return gravity_vector(p.model); }

TEST(PlantFriction, AJointBelowStaticFrictionStaysExactlyAtRest) {
  ScaraPlant plant(quiet_plant());
  plant.reset(JointState{});
  JointVector torque = holding_torque(plant.parameters());
  torque(2) += 9.0;   // f_s = 9.5 on joint 3
  torque(3) = 99.0;   // f_s = 100 on joint 4
  for (int k = 0; k < 2000; ++k) {
    plant.step(torque, kPeriod);
    ASSERT_EQ(plant.state().velocity, JointVector::Zero()) << "period " << k;
  }
  EXPECT_EQ(plant.state().position, JointVector::Zero());
}

TEST(PlantFriction, AJointAboveStaticFrictionBreaksAway) {
  ScaraPlant plant(quiet_plant());
  plant.reset(JointState{});
  JointVector torque = holding_torque(plant.parameters());
  torque(3) = 101.0;
  plant.step(torque, kPeriod);
  EXPECT_GT(plant.state().velocity(3), 0.0);
  EXPECT_EQ(plant.state().velocity(2), 0.0);
}

TEST(PlantFriction, ReachesTheSteadySlidingVelocityOfTheStribeckLaw) {
  ScaraPlant plant(quiet_plant());
  plant.reset(JointState{});
  JointVector torque = holding_torque(plant.parameters());
  torque(3) = 150.0;
  for (int k = 0; k < 1000; ++k) plant.step(torque, kPeriod);
  // Steady state: τ = f_c + (f_s − f_c) e^{−v²/s²} + f_v v, solved here by bisection.
  const FrictionParameters& f = plant.parameters().friction;
  double low = 0.0, high = 100.0;
  for (int i = 0; i < 200; ++i) {
    const double v = 0.5 * (low + high);
    const double force = f.coulomb(3) + (f.static_(3) - f.coulomb(3)) * std::exp(-v * v / (f.stribeck_velocity(3) * f.stribeck_velocity(3))) +
                         f.viscous(3) * v;
    (force > 150.0 ? high : low) = v;
  }
  EXPECT_NEAR(plant.state().velocity(3), low, 1e-6);
  EXPECT_NEAR(stribeck_friction(f, plant.state().velocity)(3), 150.0, 1e-4);
}

TEST(PlantFriction, SlidingJointComesToRestWithoutChatter) {
  ScaraPlant plant(quiet_plant());
  JointState initial;
  initial.velocity(3) = 3.0;
  plant.reset(initial);
  double previous = 3.0;
  bool stopped = false;
  for (int k = 0; k < 500; ++k) {
    plant.step(holding_torque(plant.parameters()), kPeriod);
    const double v = plant.state().velocity(3);
    ASSERT_GE(v, 0.0) << "velocity changed sign at period " << k;
    ASSERT_LE(v, previous) << "velocity grew at period " << k;
    if (stopped) {
      ASSERT_EQ(v, 0.0) << "joint left rest at period " << k;
    }
    stopped = stopped || v == 0.0;
    previous = v;
  }
  EXPECT_TRUE(stopped);
}

TEST(PlantIntegration, ConservesEnergyWithoutFrictionTorqueOrGravity) {
  PlantParameters p = quiet_plant();
  p.friction.enabled = false;
  p.model.gravity = 0.0;
  ScaraPlant plant(p);
  JointState initial;
  initial.position << 0.3, 1.1, 0.05, -0.4;
  initial.velocity << 1.5, -2.0, 0.3, 2.5;
  plant.reset(initial);
  const double energy = mechanical_energy(p.model, initial.position, initial.velocity);
  for (int k = 0; k < 1000; ++k) plant.step(JointVector::Zero(), kPeriod);
  const double after = mechanical_energy(p.model, plant.state().position, plant.state().velocity);
  EXPECT_NEAR(after / energy, 1.0, 1e-4);
  EXPECT_NE(plant.state().position, initial.position);
}

TEST(PlantIntegration, HalvingTheInnerStepChangesMapeByLessThan1e4) {
  const Scenario base = test::shipped_scenario("default");
  for (const char* kind : {"dsc", "fadsc"}) {
    for (int trajectory : {1, 2}) {
      Scenario fine = base;
      fine.plant.substeps = 2 * base.plant.substeps;
      const LoopResult coarse_run = test::run_scenario(base, kind, trajectory);
      const LoopResult fine_run = test::run_scenario(fine, kind, trajectory);
      for (int j = 0; j < kJointCount; ++j) {
        EXPECT_LT(std::abs(coarse_run.metrics.mape()(j) - fine_run.metrics.mape()(j)), 1e-4)
            << kind << " trajectory " << trajectory << " joint " << j + 1;
      }
    }
  }
}

TEST(PlantLimits, SaturatesTorqueAndIgnoresNonFiniteCommands) {
  PlantParameters p = quiet_plant();
  p.torque_limit = JointVector::Constant(20.0);
  p.torque_limit(2) = 100.0;
  ScaraPlant plant(p);
  plant.reset(JointState{});
  plant.step(JointVector(50.0, -50.0, std::nan(""), 5.0), kPeriod);
  EXPECT_EQ(plant.applied_torque(), JointVector(20.0, -20.0, 0.0, 5.0));
  EXPECT_TRUE(plant.state().position.allFinite());
}

TEST(PlantLimits, TheDriveSlewLimitClipsTheChangePerPeriodAndCountsThePeriodsItClipped) {
  PlantParameters p = quiet_plant();
  p.torque_rate_limit = JointVector(1.0, 2.0, 50.0, 0.5);
  ScaraPlant plant(p);
  plant.reset(JointState{});
  plant.step(JointVector(0.5, -10.0, 10.0, 0.25), kPeriod);  // from 0: joint 2 clipped to -2
  EXPECT_EQ(plant.applied_torque(), JointVector(0.5, -2.0, 10.0, 0.25));
  EXPECT_EQ(plant.rate_limited_periods(), 1);
  plant.step(JointVector(0.5, -10.0, 10.0, 0.25), kPeriod);  // -2 -> -4
  EXPECT_EQ(plant.applied_torque(), JointVector(0.5, -4.0, 10.0, 0.25));
  plant.step(JointVector(1.0, -5.0, -30.0, 0.5), kPeriod);  // every change within its limit
  EXPECT_EQ(plant.applied_torque(), JointVector(1.0, -5.0, -30.0, 0.5));
  EXPECT_EQ(plant.rate_limited_periods(), 2) << "counted per period, not per joint";
  plant.reset(JointState{});
  EXPECT_EQ(plant.rate_limited_periods(), 0);
  // Off (the default, infinity): the command passes bit for bit.
  ScaraPlant off(quiet_plant());
  off.reset(JointState{});
  off.step(JointVector(1e3, -1e3, 0.1, 3.3), kPeriod);
  EXPECT_EQ(off.applied_torque(), JointVector(1e3, -1e3, 0.1, 3.3));
  EXPECT_EQ(off.rate_limited_periods(), 0);
  PlantParameters bad = quiet_plant();
  bad.torque_rate_limit(1) = 0.0;
  EXPECT_THROW(ScaraPlant{bad}, std::invalid_argument);
}

TEST(PlantLimits, StopsTheShaftAtItsStrokeLimit) {
  PlantParameters p = quiet_plant();
  p.stroke_min = -0.01;
  p.stroke_max = 0.02;
  ScaraPlant plant(p);
  plant.reset(JointState{});
  JointVector torque = holding_torque(p);
  torque(2) += 200.0;  // pushes d3 down (positive) hard
  for (int k = 0; k < 500; ++k) plant.step(torque, kPeriod);
  EXPECT_DOUBLE_EQ(plant.state().position(2), 0.02);
  EXPECT_EQ(plant.state().velocity(2), 0.0);
}

TEST(PlantLimits, FlagsDivergenceAndHoldsAFiniteState) {
  ScaraPlant plant(quiet_plant());
  plant.reset(JointState{});
  for (int k = 0; k < 10 && !plant.diverged(); ++k) plant.step(JointVector::Constant(1e9), kPeriod);
  EXPECT_TRUE(plant.diverged());
  EXPECT_TRUE(plant.state().position.allFinite());
  const JointState held = plant.state();
  plant.step(JointVector::Zero(), kPeriod);
  EXPECT_EQ(plant.state().position, held.position);
}

TEST(PlantValidation, RejectsParametersThatBreakTheModel) {
  PlantParameters p = quiet_plant();
  p.substeps = 0;
  EXPECT_THROW(ScaraPlant{p}, std::invalid_argument);
  p = quiet_plant();
  p.uncertainty.inertia_fraction = 1.0;
  EXPECT_THROW(ScaraPlant{p}, std::invalid_argument);
  p = quiet_plant();
  p.friction.stribeck_velocity(1) = 0.0;
  EXPECT_THROW(ScaraPlant{p}, std::invalid_argument);
}

}  // namespace
}  // namespace scara

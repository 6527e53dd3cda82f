// Tracking mode (docs/controllers.md "Tracking mode"): every law conditions its state on the
// applied torque, a law whose answers are applied is untouched, and in the closed loop a standby's
// answer stays within the active law's own period-to-period level of the applied torque.
#include <algorithm>
#include <cmath>
#include <vector>

#include <gtest/gtest.h>

#include "../support/allocation_counter.hpp"
#include "scara/controller/control_laws.hpp"
#include "scara/controller/fadsc_controller.hpp"
#include "scara/controller/fuzzy_basis.hpp"
#include "scara/controller/surface_filter.hpp"
#include "scara/controller/tracking_memory.hpp"
#include "test_support.hpp"

namespace scara {
namespace {

constexpr double kPeriod = 0.001;

JointState state_at(int k) {
  JointState s;
  const double t = k * kPeriod;
  s.position << 0.1 + 0.2 * std::sin(t), -0.2, 0.05 * t, 0.3 * std::cos(2 * t);
  s.velocity << 0.2 * std::cos(t), 0.0, 0.05, -0.6 * std::sin(2 * t);
  s.time_s = t;
  return s;
}

JointReference reference_at(int k) {
  JointReference r;
  const double t = k * kPeriod;
  r.position << 0.12 + 0.2 * std::sin(t), -0.15, 0.04, 0.2;
  r.velocity << 0.4, 0.3, 0.0, 0.8;
  r.time_s = t;
  return r;
}

TEST(TrackingMemory, ConditionsOnlyOnTheAnsweredPeriodAndOnlyWhenTheAppliedTorqueDiffers) {
  const Scenario scenario = test::shipped_scenario("default");
  auto law = make_controller("dsc", scenario);
  TrackingMemory memory;
  const JointVector answer = law->update(0.0, state_at(0), reference_at(0));
  memory.answered(0, answer);
  EXPECT_FALSE(memory.applied(*law, 0, answer)) << "its own answer was applied: untouched";
  memory.answered(1, answer);
  EXPECT_FALSE(memory.applied(*law, 0, answer + JointVector::Ones())) << "not the period it answered";
  EXPECT_TRUE(memory.applied(*law, 1, answer + JointVector::Ones()));
  EXPECT_FALSE(memory.applied(*law, 1, answer + JointVector::Ones())) << "told once per answer";
  EXPECT_EQ(memory.tracked_periods(), 1U);
}

// A law never conditioned is the bare law, bit for bit; conditioned once, its next answer moves by
// the difference it was told (DSC, CTC: the bias), then the difference fades with T_b.
TEST(TrackingMode, DscAndCtcCarryTheDifferenceAsABiasThatFadesWithTheirTimeConstant) {
  const Scenario scenario = test::shipped_scenario("default");
  for (const char* kind : {"dsc", "ctc"}) {
    auto tracked = make_controller(kind, scenario);
    auto bare = make_controller(kind, scenario);
    const JointVector answer = tracked->update(0.0, state_at(0), reference_at(0));
    EXPECT_EQ(answer, bare->update(0.0, state_at(0), reference_at(0))) << kind;
    const JointVector offset(30.0, -20.0, 5.0, 100.0);
    tracked->track(answer + offset);
    const JointVector first = tracked->update(kPeriod, state_at(1), reference_at(1));
    const JointVector first_bare = bare->update(kPeriod, state_at(1), reference_at(1));
    EXPECT_LT((first - first_bare - offset).norm(), 1e-9) << kind << ": the applied torque plus the law's own change";
    // Applied from now on: the bias decays by e^{-T/T_b} a period (T_b = 0.2 s).
    const double release = std::exp(-kPeriod / 0.2);
    for (int k = 2; k < 200; ++k) {
      const JointVector a = tracked->update(k * kPeriod, state_at(k), reference_at(k));
      const JointVector b = bare->update(k * kPeriod, state_at(k), reference_at(k));
      EXPECT_LT((a - b - offset * std::pow(release, k - 1)).norm(), 1e-8) << kind << " period " << k;
    }
    tracked->reset();
    bare->reset();
    EXPECT_EQ(tracked->update(0.0, state_at(0), reference_at(0)), bare->update(0.0, state_at(0), reference_at(0)))
        << kind << ": reset forgets the bias";
  }
}

// FADSC: the period's eq. 36 step is replaced by the projection that makes eq. 33 give the applied
// torque at the same input, and the weights do not wind up however long S2 stays large.
TEST(TrackingMode, FadscConditionsItsWeightsSoThatEquation33GivesTheAppliedTorque) {
  FadscParameters p;
  p.adaptation_gain = 3e4;
  p.leakage = 0.1;
  FadscController fadsc(p);
  fadsc.configure(kPeriod);
  FuzzyBasis basis(p.sets, 4);
  Eigen::VectorXd gamma(81);
  const JointVector answer = fadsc.update(0.0, state_at(0), reference_at(0));
  const JointVector applied = answer + JointVector(10.0, -5.0, 2.0, 40.0);
  fadsc.track(applied);
  basis.evaluate(state_at(0).position.data(), gamma);
  // Weights were zero before period 0: the fuzzy output is now exactly −(applied − answer).
  for (int j = 0; j < 4; ++j) {
    EXPECT_NEAR(-gamma.dot(fadsc.weights().col(j)), applied(j) - answer(j), 1e-9) << "joint " << j;
  }
  // Held far from its own law (the arm is not where FADSC wants it) for 10 s in the shadow: with
  // eq. 36 the weights integrate S2; in tracking mode they only reproduce the applied torque.
  FadscController shadow(p), adapting(p);
  shadow.configure(kPeriod);
  adapting.configure(kPeriod);
  for (int k = 0; k < 10000; ++k) {
    JointState stuck = state_at(0);
    stuck.time_s = k * kPeriod;
    shadow.update(k * kPeriod, stuck, reference_at(k));
    adapting.update(k * kPeriod, stuck, reference_at(k));
    shadow.track(JointVector(5.0, 5.0, -60.0, 1.0));
  }
  EXPECT_GT(adapting.adaptive_weight_norm(), 50.0 * shadow.adaptive_weight_norm())
      << "eq. 36 winds up on errors it does not control; tracking mode does not";
  const JointVector next = shadow.update(10.0, state_at(0), reference_at(10000));
  EXPECT_LT((next - JointVector(5.0, 5.0, -60.0, 1.0)).cwiseAbs().maxCoeff(), 1.0)
      << "its answer continues from the applied torque";
}

TEST(TrackingMode, UpdateAndTrackAllocateNothing) {
  const Scenario scenario = test::shipped_scenario("default");
  for (const std::string& kind : control_law_names()) {
    auto law = make_controller(kind, scenario);
    TrackingMemory memory;
    JointVector torque = law->update(0.0, state_at(0), reference_at(0));
    memory.answered(0, torque);
    const long before = test::allocation_count();
    for (int k = 1; k < 1000; ++k) {
      memory.applied(*law, k - 1, torque + JointVector::Constant(k % 3));
      torque = law->update(k * kPeriod, state_at(k), reference_at(k));
      memory.answered(k, torque);
    }
    EXPECT_EQ(test::allocation_count() - before, 0) << kind;
    EXPECT_TRUE(torque.allFinite()) << kind;
  }
}

// max(2 p99, max) of |Δτ_j| per joint over `changes` (the laws' own level, docs/deployment.md).
JointVector own_level(const std::vector<JointVector>& changes) {
  JointVector level;
  for (int j = 0; j < kJointCount; ++j) {
    std::vector<double> values;
    for (const auto& v : changes) values.push_back(v(j));
    std::sort(values.begin(), values.end());
    level(j) = std::max(2.0 * values[static_cast<std::size_t>(std::ceil(0.99 * values.size())) - 1], values.back());
  }
  return level;
}

// |τ(k) − τ(k − 1)| of `kind` applied alone, periods 1000 … 5999.
std::vector<JointVector> solo_changes(const Scenario& scenario, const std::string& kind, int trajectory) {
  ScaraPlant plant(scenario.plant);
  auto law = make_controller(kind, scenario);
  const TrajectoryGenerator reference = make_trajectory(trajectory, scenario);
  plant.reset(scenario.initial_state);
  std::vector<JointVector> changes;
  JointVector before = JointVector::Zero();
  for (int k = 0; k < 6000; ++k) {
    const double t = k * scenario.control_period_s;
    const JointVector torque = law->update(t, plant.state(), reference.sample(t));
    if (k >= 1000) changes.push_back((torque - before).cwiseAbs());
    before = torque;
    plant.step(torque, scenario.control_period_s);
  }
  return changes;
}

// The closed loop with a standby in tracking mode: its answer is within the laws' own
// period-to-period level of the applied torque, period by period (issue "Bumpless under real
// timing", item 3). The level: max(2 p99, max) of |Δτ| of each law applied alone on the same
// trajectory, the larger of the two. DSC active and FADSC standby and the other way round.
TEST(TrackingMode, AStandbysAnswerStaysWithinTheLawsOwnLevelOfTheAppliedTorque) {
  const Scenario scenario = test::shipped_scenario("default");
  for (const auto& [active_kind, standby_kind] : {std::pair{"dsc", "fadsc"}, std::pair{"fadsc", "dsc"}}) {
    for (const int trajectory : {1, 2}) {
      const JointVector level = own_level(solo_changes(scenario, active_kind, trajectory))
                                    .cwiseMax(own_level(solo_changes(scenario, standby_kind, trajectory)));
      ScaraPlant plant(scenario.plant);
      auto active = make_controller(active_kind, scenario);
      auto standby = make_controller(standby_kind, scenario);
      const TrajectoryGenerator reference = make_trajectory(trajectory, scenario);
      TrackingMemory memory;
      plant.reset(scenario.initial_state);
      JointVector worst = JointVector::Zero();
      JointVector applied_before = JointVector::Zero();
      for (int k = 0; k < 6000; ++k) {
        const double t = k * scenario.control_period_s;
        const JointReference r = reference.sample(t);
        memory.applied(*standby, k - 1, applied_before);
        const JointVector applied = active->update(t, plant.state(), r);
        const JointVector shadow = standby->update(t, plant.state(), r);
        memory.answered(k, shadow);
        if (k >= 1000) worst = worst.cwiseMax((shadow - applied).cwiseAbs());
        applied_before = applied;
        plant.step(applied, scenario.control_period_s);
      }
      for (int j = 0; j < kJointCount; ++j) {
        EXPECT_LE(worst(j), level(j)) << active_kind << " active, " << standby_kind << " standby, trajectory "
                                      << trajectory << ", joint " << j + 1;
      }
    }
  }
}

}  // namespace
}  // namespace scara

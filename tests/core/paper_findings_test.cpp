// The closed-loop findings the scenarios rest on (docs/scenarios.md): the default scenario
// makes FADSC beat DSC everywhere, the literal paper shows its failure modes, and each of the
// three changes is needed.

#include <gtest/gtest.h>

#include "test_support.hpp"

namespace scara {
namespace {

TEST(DefaultScenario, FadscBeatsDscOnEveryJointOfBothTrajectories) {
  const Scenario scenario = test::shipped_scenario("default");
  for (int trajectory : {1, 2}) {
    const LoopResult dsc = test::run_scenario(scenario, "dsc", trajectory);
    const LoopResult fadsc = test::run_scenario(scenario, "fadsc", trajectory);
    ASSERT_FALSE(dsc.diverged);
    ASSERT_FALSE(fadsc.diverged);
    for (int j = 0; j < kJointCount; ++j) {
      EXPECT_LT(fadsc.metrics.mape()(j), dsc.metrics.mape()(j)) << "trajectory " << trajectory << " joint " << j + 1;
      EXPECT_LT(fadsc.metrics.iae()(j), dsc.metrics.iae()(j)) << "trajectory " << trajectory << " joint " << j + 1;
    }
  }
}

TEST(LiteralPaper, FadscCannotLearnGravityAndJointThreeSags) {
  const LoopResult literal = test::run_scenario(test::shipped_scenario("paper"), "fadsc", 1);
  const LoopResult fixed = test::run_scenario(test::shipped_scenario("default"), "fadsc", 1);
  EXPECT_GT(literal.metrics.mape()(2), 0.5);  // the trajectory itself peaks at about 0.45 m
  EXPECT_LT(fixed.metrics.mape()(2), 0.1);
}

TEST(LiteralPaper, JointFourLoopIsUnstableOnceFrictionLetsGo) {
  // Without friction nothing holds joint 4 and c2 T / J4 ≈ 37 ≫ 2: it diverges in milliseconds.
  Scenario scenario = test::shipped_scenario("paper");
  disable_disturbance(scenario);
  for (const char* kind : {"dsc", "fadsc"}) {
    const LoopResult run = test::run_scenario(scenario, kind, 1);
    EXPECT_TRUE(run.diverged) << kind;
    EXPECT_LT(run.diverged_at_s, 0.05) << kind;
  }
}

TEST(DefaultScenario, EachOfTheThreeChangesIsNeeded) {
  const Scenario base = test::shipped_scenario("default");
  const LoopResult reference = test::run_scenario(base, "fadsc", 1);
  ASSERT_FALSE(reference.diverged);

  Scenario no_drive = base;  // change 1 undone
  no_drive.plant.model.drive_inertia(3) = 0.0;
  no_drive.controllers.dsc.nominal_model.drive_inertia(3) = 0.0;
  const LoopResult diverging = test::run_scenario(no_drive, "fadsc", 1);
  // Its commands leave loop.command_torque_bound within a few periods: rejected, so the
  // command-loss policy stops the arm safely (docs/loop-decisions.md) before the state diverges.
  EXPECT_TRUE(diverging.diverged || diverging.decisions.stop_period >= 0);
  EXPECT_GT(diverging.decisions.rejected.out_of_range, 0u);
  const double stopped_at = diverging.diverged ? diverging.diverged_at_s
                                               : static_cast<double>(diverging.decisions.stop_period) * no_drive.control_period_s;
  EXPECT_LT(stopped_at, 0.1);

  Scenario strong_leakage = base;  // change 2 undone
  strong_leakage.controllers.fadsc.leakage = 15.0;
  EXPECT_GT(test::run_scenario(strong_leakage, "fadsc", 1).metrics.mape()(2), 3.0 * reference.metrics.mape()(2));

  Scenario slow_learning = base;  // change 3 undone
  slow_learning.controllers.fadsc.adaptation_gain = 200.0;
  EXPECT_GT(test::run_scenario(slow_learning, "fadsc", 1).metrics.mape()(2), 3.0 * reference.metrics.mape()(2));
}

}  // namespace
}  // namespace scara

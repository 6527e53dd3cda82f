// LockstepWait: which answers lockstep waits for, transition by transition.
#include "scara/loop/lockstep_wait.hpp"

#include <gtest/gtest.h>

namespace scara::loop {
namespace {

ArbiterParameters params() {
  ArbiterParameters p;
  p.controller_ids = {1, 2, 3};
  p.standby_eligible_after = 1;
  return p;
}

TEST(LockstepWait, WaitsForEveryLaunchedControllerAndOnlyThem) {
  Arbiter arbiter(params());
  LockstepWait wait(params(), {1, 2});
  const FaultSchedule none;
  arbiter.open_period(0, 0);
  EXPECT_FALSE(wait.complete(arbiter, none));
  arbiter.offer({1, 0, JointVector::Zero(), 0});
  EXPECT_FALSE(wait.complete(arbiter, none)) << "2 is launched too";
  arbiter.offer({2, 0, JointVector::Zero(), 0});
  EXPECT_TRUE(wait.complete(arbiter, none)) << "3 was never launched nor registered";
}

TEST(LockstepWait, ARegisteredControllerIsExpectedFromThenOn) {
  Arbiter arbiter(params());
  LockstepWait wait(params(), {1});
  const FaultSchedule none;
  arbiter.open_period(0, 0);
  arbiter.offer({1, 0, JointVector::Zero(), 0});
  arbiter.offer({3, 0, JointVector::Zero(), 0});  // a swapped-in controller registers
  arbiter.close_period();
  arbiter.open_period(1, 0);
  arbiter.offer({1, 1, JointVector::Zero(), 0});
  EXPECT_TRUE(wait.expects(arbiter, none, 3, 1));
  EXPECT_FALSE(wait.complete(arbiter, none));
}

TEST(LockstepWait, AScriptedSwapsControllerIsWaitedForFromItsJoinPeriodOnly) {
  Arbiter arbiter(params());
  LockstepWait wait(params(), {1});
  wait.join(3, 2);
  const FaultSchedule none;
  arbiter.open_period(1, 0);
  arbiter.offer({1, 1, JointVector::Zero(), 0});
  EXPECT_FALSE(wait.expects(arbiter, none, 3, 1));
  EXPECT_TRUE(wait.complete(arbiter, none)) << "before its join period 3 is not waited for";
  arbiter.close_period();
  arbiter.open_period(2, 0);
  arbiter.offer({1, 2, JointVector::Zero(), 0});
  EXPECT_TRUE(wait.expects(arbiter, none, 3, 2));
  EXPECT_FALSE(wait.complete(arbiter, none)) << "period 2 is held until the joining controller answers";
  arbiter.offer({3, 2, JointVector::Zero(), 0});
  EXPECT_TRUE(wait.complete(arbiter, none));
  EXPECT_THROW(wait.join(9, 0), std::invalid_argument);
}

TEST(LockstepWait, TheFaultScheduleSaysWhoWillNotAnswer) {
  Arbiter arbiter(params());
  LockstepWait wait(params(), {1, 2});
  const FaultSchedule faults = FaultSchedule::parse({"silent:1@5+2", "nan:2@5+1", "drop-state@9+1"});
  arbiter.open_period(5, 0);
  EXPECT_FALSE(wait.expects(arbiter, faults, 1, 5));
  EXPECT_TRUE(wait.expects(arbiter, faults, 2, 5)) << "a non-finite answer is sent: waited for, though rejected";
  EXPECT_FALSE(wait.complete(arbiter, faults));
  wait.non_finite_answer(2, 4);
  EXPECT_FALSE(wait.complete(arbiter, faults)) << "a non-finite answer to an earlier period does not answer 5";
  wait.non_finite_answer(2, 5);
  EXPECT_TRUE(wait.complete(arbiter, faults)) << "the plant's screening rejected 2's nan answer to 5: it answered";
  EXPECT_TRUE(wait.expects(arbiter, faults, 2, 6));
  EXPECT_FALSE(wait.expects(arbiter, faults, 2, 9));
}

TEST(LockstepWait, TheWatchdogMarksTheSilentDeadUntilTheyAreHeardFrom) {
  Arbiter arbiter(params());
  LockstepWait wait(params(), {1, 2});
  const FaultSchedule none;
  arbiter.open_period(0, 0);
  arbiter.offer({2, 0, JointVector::Zero(), 0});
  EXPECT_EQ(wait.expire(arbiter, none), 1);
  EXPECT_TRUE(wait.dead(1));
  EXPECT_FALSE(wait.dead(2));
  EXPECT_TRUE(wait.complete(arbiter, none)) << "a dead controller is not waited for";
  wait.heard_from(1);
  EXPECT_FALSE(wait.dead(1));
  EXPECT_FALSE(wait.complete(arbiter, none));
}

TEST(LockstepWait, AControllerThatLeftIsNotWaitedForUntilItsIdAnswersAgain) {
  // deploy/swap --to KIND stops the old process after the blend: its writer unmatches, and the
  // plant must not hold the next period for the 5 s watchdog.
  Arbiter arbiter(params());
  LockstepWait wait(params(), {1, 2});
  const FaultSchedule none;
  arbiter.open_period(0, 0);
  arbiter.offer({2, 0, JointVector::Zero(), 0});
  EXPECT_FALSE(wait.complete(arbiter, none)) << "1 is launched and expected";
  wait.left(1);
  EXPECT_TRUE(wait.dead(1));
  EXPECT_TRUE(wait.complete(arbiter, none)) << "1 left: not waited for";
  wait.left(7);  // an id the arbiter does not accept: ignored
  EXPECT_FALSE(wait.dead(2));
  wait.heard_from(1);  // a new process answering for id 1
  EXPECT_FALSE(wait.complete(arbiter, none));
}

TEST(LockstepWait, ANonFiniteAnswerOutsideANanPeriodAnswersNothing) {
  // A rogue writer may carry any accepted id: its nan must not close a period (DdsLoop.BadCommands...).
  Arbiter arbiter(params());
  LockstepWait wait(params(), {1});
  const FaultSchedule none;
  arbiter.open_period(0, 0);
  wait.non_finite_answer(1, 0);
  EXPECT_FALSE(wait.complete(arbiter, none));
  wait.non_finite_answer(7, 0);  // an id the arbiter does not accept: ignored
  arbiter.offer({1, 0, JointVector::Zero(), 0});
  EXPECT_TRUE(wait.complete(arbiter, none));
}

TEST(LockstepWait, AnUnknownLaunchedIdIsRefusedNamingIt) {
  try {
    LockstepWait wait(params(), {9});
    FAIL();
  } catch (const std::invalid_argument& error) {
    EXPECT_NE(std::string(error.what()).find("--launched-controllers: id 9"), std::string::npos);
  }
}

}  // namespace
}  // namespace scara::loop

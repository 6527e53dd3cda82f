// StateReferencePairing: state k answered with reference k, whichever arrives first.
#include "scara/controller/state_reference_pairing.hpp"

#include <gtest/gtest.h>

namespace scara {
namespace {

JointReference reference(double q) {
  JointReference r;
  r.position.setConstant(q);
  return r;
}

TEST(StateReferencePairing, ReferenceAheadAnswersTheStateAtOnce) {
  StateReferencePairing<int> pairing;
  EXPECT_EQ(pairing.on_reference(0, reference(0.5)), nullptr);
  const JointReference* r = pairing.on_state(0, 100);
  ASSERT_NE(r, nullptr);
  EXPECT_EQ(r->position(0), 0.5);
  pairing.answered(0);
  EXPECT_EQ(pairing.last_answered(), 0);
  EXPECT_EQ(pairing.reference_waits(), 0u);
}

TEST(StateReferencePairing, AStateBeforeItsReferenceIsParkedThenAnswered) {
  StateReferencePairing<int> pairing;
  EXPECT_EQ(pairing.on_state(3, 103), nullptr);
  EXPECT_EQ(pairing.reference_waits(), 1u);
  EXPECT_EQ(pairing.on_reference(2, reference(0.2)), nullptr) << "not the parked period";
  const int* parked = pairing.on_reference(3, reference(0.3));
  ASSERT_NE(parked, nullptr);
  EXPECT_EQ(*parked, 103);
  pairing.answered(3);
  EXPECT_EQ(*parked, 103) << "answered() leaves the parked state in place";
  EXPECT_EQ(pairing.reference(3).position(0), 0.3);
}

TEST(StateReferencePairing, ANewerStateReplacesAnOlderParkedOne) {
  StateReferencePairing<int> pairing;
  pairing.on_state(4, 104);
  pairing.on_state(5, 105);
  EXPECT_EQ(pairing.on_reference(4, reference(0.4)), nullptr) << "state 4 can no longer be answered in time";
  const int* parked = pairing.on_reference(5, reference(0.5));
  ASSERT_NE(parked, nullptr);
  EXPECT_EQ(*parked, 105);
}

TEST(StateReferencePairing, OldAndDuplicateStatesAreIgnored) {
  StateReferencePairing<int> pairing;
  pairing.on_reference(7, reference(0.7));
  ASSERT_NE(pairing.on_state(7, 107), nullptr);
  pairing.answered(7);
  EXPECT_EQ(pairing.on_state(7, 107), nullptr) << "duplicate";
  EXPECT_EQ(pairing.on_state(6, 106), nullptr) << "old";
  EXPECT_EQ(pairing.reference_waits(), 0u) << "neither was parked";
  EXPECT_EQ(pairing.states_received(), 3u);
}

TEST(StateReferencePairing, AnsweringALaterPeriodDropsAnOlderParkedState) {
  StateReferencePairing<int> pairing;
  pairing.on_state(8, 108);
  pairing.answered(9);
  EXPECT_EQ(pairing.on_reference(8, reference(0.8)), nullptr);
}

}  // namespace
}  // namespace scara

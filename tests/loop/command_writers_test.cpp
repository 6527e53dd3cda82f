// loop::CommandWriters (scara/loop/command_writers.hpp), transition by transition: which ids a
// departing command writer leaves unanswered in lockstep.
#include <gtest/gtest.h>

#include "scara/loop/command_writers.hpp"

namespace scara::loop {
namespace {

CommandWriters::Key key(std::uint8_t n) {
  CommandWriters::Key k{};
  k[15] = n;
  return k;
}

TEST(CommandWriters, AWriterNewForItsIdIsRegisteredOnceAndAnUnknownIdNever) {
  CommandWriters w({1, 2, 3});
  EXPECT_TRUE(w.note(1, key(1)));
  EXPECT_FALSE(w.note(1, key(1))) << "known already";
  EXPECT_FALSE(w.note(9, key(2))) << "9 is not an accepted id";
  EXPECT_EQ(w.slot_of(3), 2);
  EXPECT_EQ(w.slot_of(9), -1);
}

TEST(CommandWriters, TheIdAWriterAloneAnsweredForIsGoneWhenItLeaves) {
  CommandWriters w({1, 2, 3});
  w.note(1, key(1));
  w.note(2, key(2));
  EXPECT_EQ(w.left(key(2)), 1U << 1) << "id 2, slot 1";
  EXPECT_EQ(w.left(key(2)), 0U) << "forgotten: a second unmatch changes nothing";
}

TEST(CommandWriters, AnIdAnotherWriterStillAnswersForIsNotGone) {
  // deploy/swap --to KIND: the new process took the old one's id before the old one left.
  CommandWriters w({1, 2});
  w.note(2, key(5));
  w.note(2, key(6));
  EXPECT_EQ(w.left(key(5)), 0U);
  EXPECT_EQ(w.left(key(6)), 1U << 1);
}

TEST(CommandWriters, AnUnknownWriterLeavingChangesNothing) {
  CommandWriters w({1});
  w.note(1, key(1));
  EXPECT_EQ(w.left(key(7)), 0U);
  EXPECT_EQ(w.left(key(1)), 1U);
}

TEST(CommandWriters, TheRingKeepsTheNewestWriters) {
  CommandWriters w({1, 2});
  for (std::uint8_t n = 0; n < CommandWriters::kCapacity + 1; ++n) w.note(1, key(n));
  EXPECT_EQ(w.left(key(0)), 0U) << "the oldest was overwritten";
  EXPECT_TRUE(w.note(1, key(0))) << "so it is new again";
}

TEST(CommandWriters, AWriterThatLeftFreesItsEntrySoNoLiveWriterIsForgotten) {
  // A long lockstep run with many deploy/swap --to KIND: each swap brings a writer and stops one.
  // The standby's writer (key 100) stays the whole run and must still be known when it leaves.
  CommandWriters w({1, 2});
  w.note(2, key(100));
  for (std::uint8_t n = 0; n < 3 * CommandWriters::kCapacity; ++n) {
    EXPECT_TRUE(w.note(1, key(n)));
    if (n > 0) EXPECT_EQ(w.left(key(static_cast<std::uint8_t>(n - 1))), 0U) << "the new writer answers for id 1";
  }
  EXPECT_EQ(w.left(key(100)), 1U << 1) << "id 2, noted before 48 other writers came and went";
}

}  // namespace
}  // namespace scara::loop

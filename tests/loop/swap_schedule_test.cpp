// The scripted swap's periods (loop/swap_schedule.hpp), and the errors for bad input.
#include "scara/loop/swap_schedule.hpp"

#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

namespace scara::loop {
namespace {

void expect_error(const std::string& text, const std::string& part) {
  try {
    (void)parse_scheduled_swap(text, 0.001);
    ADD_FAILURE() << text << " was accepted";
  } catch (const std::invalid_argument& error) {
    const std::string message = error.what();
    EXPECT_NE(message.find("'" + text + "'"), std::string::npos) << message;
    EXPECT_NE(message.find(part), std::string::npos) << message;
  }
}

TEST(SwapSchedule, JoinsAtTheRoundedPeriodAndIsPromotedSettlePeriodsLater) {
  const ScheduledSwap s = schedule_swap(2, 3.0, 1000, 0.001);
  EXPECT_EQ(s.controller_id, 2);
  EXPECT_EQ(s.join_period, 3000);
  EXPECT_EQ(s.promote_period, 4000);
  EXPECT_EQ(join_period(0.0014999, 0.001), 1);
  EXPECT_EQ(join_period(0.0015, 0.001), 2) << "llround: half away from zero";
  const ScheduledSwap parsed = parse_scheduled_swap("3:2.5:200", 0.001);
  EXPECT_EQ(parsed.controller_id, 3);
  EXPECT_EQ(parsed.join_period, 2500);
  EXPECT_EQ(parsed.promote_period, 2700);
}

TEST(SwapSchedule, RefusesBadTextNamingItAndTheRule) {
  expect_error("2:3.0", "three fields");
  expect_error("x:3.0:10", "integer");
  expect_error("2:soon:10", "seconds");
  expect_error("2:-1:10", ">= 0");
  expect_error("2:3.0:0", ">= 1");
  expect_error("2:inf:10", "finite");
}

TEST(SwapSchedule, ASwapToTheInitialActiveOrTwiceToOneIdIsRefused) {
  EXPECT_THROW(check_scheduled_swaps({schedule_swap(1, 1.0, 10, 0.001)}, 1), std::invalid_argument);
  EXPECT_THROW(check_scheduled_swaps({schedule_swap(2, 1.0, 10, 0.001), schedule_swap(2, 2.0, 10, 0.001)}, 1),
               std::invalid_argument);
  EXPECT_NO_THROW(check_scheduled_swaps({schedule_swap(2, 1.0, 10, 0.001), schedule_swap(3, 2.0, 10, 0.001)}, 1));
}

}  // namespace
}  // namespace scara::loop

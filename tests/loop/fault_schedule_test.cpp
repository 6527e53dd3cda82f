// --fault parsing and the schedule's answers.
#include "scara/loop/fault_schedule.hpp"

#include <gtest/gtest.h>

namespace scara::loop {
namespace {

TEST(FaultSchedule, ParsesEveryFormAndRoundTrips) {
  for (const std::string spec : {"silent:1@2000+50", "nan:2@3000+20", "drop-state@3000+5", "drop-reference@0+1"}) {
    EXPECT_EQ(to_string(parse_fault(spec)), spec);
  }
  const Fault f = parse_fault("silent:3@10+4");
  EXPECT_EQ(f.kind, FaultKind::kSilent);
  EXPECT_EQ(f.controller_id, 3);
  EXPECT_FALSE(f.covers(9));
  EXPECT_TRUE(f.covers(10));
  EXPECT_TRUE(f.covers(13));
  EXPECT_FALSE(f.covers(14));
}

TEST(FaultSchedule, BadSpecsNameTheSpecAndTheRule) {
  const std::pair<const char*, const char*> cases[] = {
      {"silent@1+2", "needs a controller id"},  {"silent:1", "no '@P+N'"},
      {"silent:1@5", "P+N"},                    {"silent:1@5+0", "N must be >= 1"},
      {"silent:x@5+1", "ID must be a whole number"}, {"drop-state:1@5+1", "takes no controller id"},
      {"freeze:1@5+1", "unknown fault kind 'freeze'"}, {"nan:1@-5+1", "P must be a whole number"},
  };
  for (const auto& [spec, rule] : cases) {
    try {
      parse_fault(spec);
      ADD_FAILURE() << spec << " was accepted";
    } catch (const std::invalid_argument& error) {
      const std::string what = error.what();
      EXPECT_NE(what.find(std::string("'") + spec + "'"), std::string::npos) << what;
      EXPECT_NE(what.find(rule), std::string::npos) << what;
    }
  }
}

TEST(FaultSchedule, AFaultOnAControllerTheRunDoesNotHaveIsRefusedByName) {
  const FaultSchedule schedule = FaultSchedule::parse({"drop-state@5+1", "silent:2@10+5", "nan:0@3+1"});
  EXPECT_NO_THROW(schedule.check_controllers({0, 1, 2}));
  try {
    schedule.check_controllers({1, 2});
    ADD_FAILURE() << "nan:0 was accepted for ids 1, 2";
  } catch (const std::invalid_argument& error) {
    const std::string what = error.what();
    EXPECT_NE(what.find("'nan:0@3+1'"), std::string::npos) << what;
    EXPECT_NE(what.find("no controller id 0"), std::string::npos) << what;
    EXPECT_NE(what.find("ids: 1, 2"), std::string::npos) << what;
  }
  EXPECT_NO_THROW(FaultSchedule::parse({"drop-reference@1+1"}).check_controllers({}));
}

TEST(FaultSchedule, AnswersWhoRunsAndWhoDeliversAValidAnswer) {
  const FaultSchedule schedule = FaultSchedule::parse({"silent:1@10+2", "nan:2@20+1", "drop-state@30+1",
                                                       "drop-reference@40+1"});
  EXPECT_TRUE(schedule.silent(1, 10));
  EXPECT_FALSE(schedule.silent(2, 10));
  EXPECT_FALSE(schedule.runs(1, 11));
  EXPECT_TRUE(schedule.runs(1, 12));
  EXPECT_TRUE(schedule.runs(2, 20));
  EXPECT_FALSE(schedule.delivers_valid_answer(2, 20));
  EXPECT_TRUE(schedule.delivers_valid_answer(1, 20));
  EXPECT_FALSE(schedule.runs(1, 30));
  EXPECT_FALSE(schedule.runs(2, 30));
  EXPECT_TRUE(schedule.state_dropped(30));
  EXPECT_FALSE(schedule.runs(2, 40));
  EXPECT_TRUE(schedule.reference_dropped(40));
  EXPECT_TRUE(schedule.delivers_valid_answer(2, 41));
  EXPECT_EQ(schedule.specs().size(), 4u);
  EXPECT_TRUE(FaultSchedule().empty());
}

TEST(FaultSchedule, ALostStateIsTheControllersAloneAndThePlantDoesNotKnowOfIt) {
  EXPECT_EQ(to_string(parse_fault("lose-state:2@100+3")), "lose-state:2@100+3");
  const FaultSchedule schedule = FaultSchedule::parse({"lose-state:2@100+3"});
  EXPECT_TRUE(schedule.state_lost(2, 100));
  EXPECT_TRUE(schedule.state_lost(2, 102));
  EXPECT_FALSE(schedule.state_lost(2, 103));
  EXPECT_FALSE(schedule.state_lost(1, 100)) << "another controller's reader gets it";
  // The plant's view: controller 2 runs and sends its answer, so lockstep waits for it.
  EXPECT_TRUE(schedule.runs(2, 100));
  EXPECT_TRUE(schedule.delivers_valid_answer(2, 100));
  EXPECT_FALSE(schedule.state_dropped(100));
  ASSERT_NE(schedule.link_fault(), nullptr);
  EXPECT_EQ(to_string(*schedule.link_fault()), "lose-state:2@100+3");
  EXPECT_EQ(FaultSchedule::parse({"drop-state@1+1"}).link_fault(), nullptr);
  EXPECT_THROW(schedule.check_controllers({1}), std::invalid_argument) << "no controller 2 in the run";
  EXPECT_THROW(parse_fault("lose-state@1+1"), std::invalid_argument) << "it needs the id";
}

}  // namespace
}  // namespace scara::loop

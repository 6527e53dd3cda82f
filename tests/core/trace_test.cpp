// TraceWriter/read_trace: a killed writer's trace is readable to its last complete row, and a
// restarted monitor appends after it; the timing CSVs deploy/figures --timing reads.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "scara/monitor/report.hpp"

namespace scara {
namespace {

std::string path_in_temp(const std::string& name) {
  return (std::filesystem::path(::testing::TempDir()) / name).string();
}

std::string slurp(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

TEST(Trace, APartialLastRowIsIgnoredAndCutOnAppend) {
  const std::string path = path_in_temp("partial_trace.csv");
  {
    TraceWriter w(path, 1);
    for (int k = 0; k < 3; ++k) w.write(k * 0.001, JointVector::Constant(k), JointVector::Zero(), JointVector::Ones());
  }
  { std::ofstream(path, std::ios::app) << "0.003,1,2,3"; }  // what a SIGKILL mid-write can leave
  auto rows = read_trace(path);
  ASSERT_EQ(rows.size(), 3u);
  EXPECT_DOUBLE_EQ(rows[2].t, 0.002);
  EXPECT_DOUBLE_EQ(rows[2].q(0), 2.0);
  {
    TraceWriter w(path, 1, /*append=*/true);
    w.write(0.010, JointVector::Zero(), JointVector::Zero(), JointVector::Zero());
  }
  rows = read_trace(path);
  ASSERT_EQ(rows.size(), 4u);
  EXPECT_DOUBLE_EQ(rows[3].t, 0.010);
  EXPECT_EQ(slurp(path).find("0.003,1,2,3"), std::string::npos);
  EXPECT_EQ(slurp(path).rfind("t,q1", 0), 0u);  // still exactly one header, at the top
}

TEST(Trace, AppendToNothingStartsANewTrace) {
  const std::string path = path_in_temp("fresh_trace.csv");
  std::filesystem::remove(path);
  { TraceWriter w(path, 1, true); }
  EXPECT_EQ(slurp(path), "t,q1,q2,q3,q4,qd1,qd2,qd3,qd4,tau1,tau2,tau3,tau4\n");
  EXPECT_TRUE(read_trace(path).empty());
}

TEST(TimingFiles, HistogramAndMissesCsv) {
  LatencyHistogram h(1000, 100);
  h.add(1500);
  h.add(1700);
  h.add(42'000);
  write_histogram_csv(path_in_temp("h.csv"), h);
  EXPECT_EQ(slurp(path_in_temp("h.csv")), "bin_us,count\n1,2\n42,1\n");
  MissTimeline t;
  t.add(MissEvent{0.005, 5, MissSource::kStateLate, 0, 0});
  t.add(MissEvent{0.002, 2, MissSource::kPlant, 0, 0});
  write_misses_csv(path_in_temp("m.csv"), t);
  EXPECT_EQ(slurp(path_in_temp("m.csv")), "t,period,source\n0.002000,2,plant\n0.005000,5,state_late\n");
  TimingMonitor::Config c;
  TimingMonitor m(c);
  const auto j = timing_report(m);
  EXPECT_EQ(j["deadline_miss_sources"]["plant"], 0);
  EXPECT_TRUE(j["deadline_miss_sources"]["dds_deadline_status"].is_null());
}

}  // namespace
}  // namespace scara

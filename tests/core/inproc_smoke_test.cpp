// deploy/launch --inproc, run as a user would: its files and their schema.

#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

namespace {

std::string run_dir(const std::string& name) { return ::testing::TempDir() + "/inproc_" + name; }

int launch(const std::string& arguments) {
  const std::string command = std::string(SCARA_SOURCE_DIR) + "/deploy/launch --inproc --build-dir " +
                              SCARA_BINARY_DIR + " " + arguments + " > /dev/null 2>&1";
  return std::system(command.c_str());
}

TEST(InprocLaunch, WritesTheReportAndTraceSchema) {
  const std::string out = run_dir("schema");
  ASSERT_EQ(launch("--controller dsc --trajectory 2 --duration 1.5 --out " + out), 0);
  std::ifstream report_file(out + "/report.json");
  ASSERT_TRUE(report_file.good());
  const nlohmann::json report = nlohmann::json::parse(report_file);
  for (const char* key : {"scenario", "controller", "trajectory", "clock", "duration_s", "periods", "joints"}) {
    EXPECT_TRUE(report.contains(key)) << key;
  }
  EXPECT_EQ(report["scenario"], "default");
  EXPECT_EQ(report["controller"], "dsc");
  EXPECT_EQ(report["trajectory"], 2);
  EXPECT_EQ(report["clock"], "inproc");
  EXPECT_EQ(report["periods"], 1500);
  ASSERT_EQ(report["joints"].size(), 4u);
  for (const auto& joint : report["joints"]) {
    EXPECT_GT(joint["mape"].get<double>(), 0.0);
    EXPECT_NEAR(joint["iae_mean"].get<double>() * 1.5, joint["iae"].get<double>(), 1e-12);
  }
  std::ifstream trace(out + "/trace.csv");
  std::string header;
  std::getline(trace, header);
  EXPECT_EQ(header, "t,q1,q2,q3,q4,qd1,qd2,qd3,qd4,tau1,tau2,tau3,tau4");
  int rows = 0;
  for (std::string line; std::getline(trace, line);) ++rows;
  EXPECT_EQ(rows, 1500);
}

TEST(InprocLaunch, RejectsBadInputWithAClearExitStatus) {
  EXPECT_NE(launch("--duration -1 --out " + run_dir("bad1")), 0);
  EXPECT_NE(launch("--controller pid --out " + run_dir("bad2")), 0);
  EXPECT_NE(launch("--scenario does-not-exist --out " + run_dir("bad3")), 0);
}

}  // namespace

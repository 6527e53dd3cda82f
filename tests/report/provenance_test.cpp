// The provenance helper (scara/provenance/gather.hpp) and its JSON (scara/monitor/report.hpp):
// SHA-256 against the FIPS 180-2 / NIST example vectors, shell quoting that reads back as
// Python's shlex.join, the start time's format, and "provenance" in make_report's output.
#include <chrono>
#include <cstdlib>
#include <fstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "scara/monitor/report.hpp"
#include "scara/monitor/tracking_metrics.hpp"
#include "scara/provenance/gather.hpp"

#include "../core/scratch.hpp"

namespace {

using scara::provenance::sha256_file_hex;
using scara::provenance::sha256_hex;
using scara::provenance::shell_join;

TEST(Sha256, KnownVectors) {
  EXPECT_EQ(sha256_hex(""), "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
  EXPECT_EQ(sha256_hex("abc"), "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  EXPECT_EQ(sha256_hex("abcdbcdecdefdefgefghfghighijhijkijkljklmklmnlmnomnopnopq"),
            "248d6a61d20638b8e5c026930c3e6039a33ce45964ff2167f6ecedd419db06c1");
}

TEST(Sha256, FileOfAMillionAIsHashedAcrossBlocks) {
  // 10^6 'a' (the NIST long message): more than one 64 KiB read block.
  const std::string path = (scara::test::scratch_dir("sha256") / "million-a.txt").string();
  std::ofstream(path, std::ios::binary) << std::string(1000000, 'a');
  EXPECT_EQ(sha256_file_hex(path), "cdc76e5c9914fb9281a1c7e284d73e67f1809a48a497200e046d39ccc7112cd0");
  const std::string empty = (scara::test::scratch_dir("sha256") / "empty.txt").string();
  std::ofstream(empty, std::ios::binary).flush();
  EXPECT_EQ(sha256_file_hex(empty), sha256_hex(""));
}

TEST(Sha256, AMissingFileIsAnErrorNamingIt) {
  try {
    sha256_file_hex("/nonexistent/scenario.yaml");
    FAIL() << "no error for a missing file";
  } catch (const std::runtime_error& error) {
    EXPECT_NE(std::string(error.what()).find("'/nonexistent/scenario.yaml'"), std::string::npos) << error.what();
    EXPECT_NE(std::string(error.what()).find("No such file"), std::string::npos) << error.what();
  }
}

TEST(ShellJoin, QuotesAsShlexJoin) {
  // Expected strings are Python 3's shlex.join of the same words.
  EXPECT_EQ(shell_join({"deploy/launch", "--set", "controllers.fadsc.k=15", "--out", "runs/a-b_c@1%2+3,4:5"}),
            "deploy/launch --set controllers.fadsc.k=15 --out runs/a-b_c@1%2+3,4:5");
  EXPECT_EQ(shell_join({"a b", ""}), "'a b' ''");
  EXPECT_EQ(shell_join({"it's"}), "'it'\"'\"'s'");
  EXPECT_EQ(shell_join({"model.drive_inertia=[0, 0, 0, 0.05]"}), "'model.drive_inertia=[0, 0, 0, 0.05]'");
  EXPECT_EQ(shell_join({"$HOME", "a*b", "x;y", "tab\there", "caf\xc3\xa9"}),
            "'$HOME' 'a*b' 'x;y' 'tab\there' 'caf\xc3\xa9'");
  EXPECT_EQ(shell_join({}), "");
}

TEST(ProcessStart, CommandLineFromTheLauncherOrArgv) {
  const char* argv[] = {"./scara_inproc", "--out", "my runs"};
  ::unsetenv(scara::provenance::kCommandLineVariable);
  EXPECT_EQ(scara::provenance::process_start(3, argv).command_line, "./scara_inproc --out 'my runs'");
  ::setenv(scara::provenance::kCommandLineVariable, "deploy/launch --inproc", 1);
  EXPECT_EQ(scara::provenance::process_start(3, argv).command_line, "deploy/launch --inproc");
  ::setenv(scara::provenance::kCommandLineVariable, "", 1);  // empty: not set by a launcher
  EXPECT_EQ(scara::provenance::process_start(3, argv).command_line, "./scara_inproc --out 'my runs'");
  ::unsetenv(scara::provenance::kCommandLineVariable);
}

TEST(ProcessStart, StartTimeIsIso8601Utc) {
  EXPECT_EQ(scara::provenance::utc_iso8601(std::chrono::system_clock::time_point{}), "1970-01-01T00:00:00Z");
  EXPECT_EQ(scara::provenance::utc_iso8601(std::chrono::system_clock::from_time_t(1709251199)),
            "2024-02-29T23:59:59Z");
}

TEST(Provenance, GatheredAndWrittenIntoTheReport) {
  const std::string scenario = (scara::test::scratch_dir("provenance") / "s.yaml").string();
  std::ofstream(scenario, std::ios::binary) << "abc";
  scara::RunDescription run{"s", "fadsc", 1, "inproc", true, {}};
  run.provenance = scara::provenance::gather({"scara_inproc --set a=1", "2024-02-29T23:59:59Z"}, scenario, {"a=1", "b=2"});
  run.provenance.fastdds = "2.9.1";
  const nlohmann::json report = scara::make_report(run, scara::TrackingMetrics{}, scara::ControlEffort{}, 0);
  EXPECT_EQ(report["schema_version"], scara::kReportSchemaVersion);
  const nlohmann::json& p = report["provenance"];
  EXPECT_EQ(p["scenario"]["file"], scenario);
  EXPECT_EQ(p["scenario"]["sha256"], "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  EXPECT_EQ(p["overrides"], nlohmann::json::array({"a=1", "b=2"}));
  EXPECT_EQ(p["command_line"], "scara_inproc --set a=1");
  EXPECT_EQ(p["started_utc"], "2024-02-29T23:59:59Z");
  EXPECT_EQ(p["versions"]["fastdds"], "2.9.1");
  EXPECT_TRUE(p["versions"]["cyclonedds"].is_null());
  EXPECT_EQ(p["versions"]["eigen"], std::to_string(EIGEN_WORLD_VERSION) + "." + std::to_string(EIGEN_MAJOR_VERSION) +
                                        "." + std::to_string(EIGEN_MINOR_VERSION));
  const scara::provenance::BuildCommit commit = scara::provenance::build_commit();
  EXPECT_EQ(p["commit"]["id"], commit.id);
  EXPECT_EQ(p["commit"]["dirty"].is_null(), !commit.dirty.has_value());
  EXPECT_FALSE(p["host"].get<std::string>().empty());
}

}  // namespace

// Realtime, no standby: the only controller SIGSTOPped for 500 ms. What must hold however slow the
// machine is: the plant holds the last command for H periods (the report's hold_periods), ramps it to zero over R, latches
// the stop (torque off, brakes closed) and says why; after SIGCONT the stop stays latched.
// Exact periods belong to the deterministic tests (LockstepFaults, InprocFaults). Domain 178.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <filesystem>

#include "fault_support.hpp"
#include "scara/monitor/report.hpp"

namespace scara::test {
namespace {

// The plant's live view, as first written after `since` (it is rewritten every 200 ms): its period
// count is then at least the plant's period at `since`. Null when none comes within timeout_s.
nlohmann::json live_written_after(const std::string& dir, std::filesystem::file_time_type since, double timeout_s) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  const std::filesystem::path path = dir + "/live_plant.json";
  while (std::chrono::steady_clock::now() < deadline) {
    std::error_code error;
    if (std::filesystem::last_write_time(path, error) > since && !error) {
      const auto live = try_json(path.string());
      if (live.is_object()) return live;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return nullptr;
}

TEST(CommandLossRealtime, SigstopOfTheOnlyControllerHoldsRampsAndLatchesAStop) {
  const std::string dir = fresh_dir("fault/command_loss_sigstop");
  Child dds(launch(dir, 178, "realtime", "4", {"--controller", "fadsc"}), dir + "/launch.log");
  ASSERT_TRUE(wait_for_text(dir + "/plant.log", "starting the loop", 60)) << read_file(dir + "/launch.log");
  const auto live = wait_for_periods(dir, 1000, 30);
  ASSERT_TRUE(live.is_object()) << read_file(dir + "/launch.log");
  const auto before = live["periods"].get<std::int64_t>();
  const auto pids = read_json(dir + "/pids.json");
  const pid_t controller = pids["controllers"][0]["pid"].get<pid_t>();
  std::vector<pid_t> groups = run_pids(dir);
  groups.push_back(dds.pid());
  const auto stopped_at = std::filesystem::file_time_type::clock::now();
  ASSERT_EQ(::kill(controller, SIGSTOP), 0);
  // An upper bound of the plant's period at the SIGSTOP, then the controller stays stopped until
  // the plant has run well past hold + ramp (defaults 20 + 50) after it, however slow the machine.
  const auto during = live_written_after(dir, stopped_at, 30);
  const auto stop_bound = during.is_object() ? during["periods"].get<std::int64_t>() : -1;
  const auto long_after = wait_for_periods(dir, std::max(stop_bound, before) + 200, 60);
  ASSERT_EQ(::kill(controller, SIGCONT), 0);
  ASSERT_TRUE(during.is_object()) << "no live view of the plant after the SIGSTOP";
  EXPECT_TRUE(long_after.is_object()) << "the plant did not run 200 periods on";
  EXPECT_NE(dds.wait(150), -1) << "the launcher hung";
  EXPECT_TRUE(nothing_left(groups));

  const auto report = read_json(dir + "/report.json");
  ASSERT_TRUE(report["plant_final_report"].get<bool>()) << read_file(dir + "/launch.log");
  const auto& loss = report["command_loss"];
  const int H = loss["hold_periods"].get<int>(), R = loss["ramp_periods"].get<int>();
  ASSERT_TRUE(loss["safe_stop"].get<bool>()) << loss.dump();
  EXPECT_TRUE(report["safe_stop"].get<bool>());
  EXPECT_NE(loss["reason"].get<std::string>().find("no accepted command"), std::string::npos);
  const auto stop = loss["safe_stop_period"].get<std::int64_t>();
  // The silence began after the stop signal was sent (the loop was answered up to `before`) and
  // the stop latches H + R periods after the last applied command.
  EXPECT_GT(stop, before) << "stopped before the controller was";
  EXPECT_LE(stop, stop_bound + H + R + 1);
  // At least the stop's own H and R: isolated misses earlier in a loaded run are held too.
  EXPECT_GE(loss["held_periods"].get<int>(), H);
  EXPECT_GE(loss["ramped_periods"].get<int>(), R);
  // The silent periods are the loop's misses (the plant woke in time, no answer came): at least
  // the H + R before the stop. A slow host adds a host miss per stall at most (a stall of more
  // than 2 periods re-anchors the schedule), so this holds on a loaded machine too.
  const auto& causes = report["deadline_miss_causes"];
  EXPECT_EQ(causes["host"].get<std::int64_t>() + causes["loop"].get<std::int64_t>(),
            report["deadline_misses"].get<std::int64_t>());
  EXPECT_GE(causes["loop"].get<std::int64_t>(), H + R);

  // The trace (the plant's own decisions): held, ramped to zero, zero to the end.
  const auto rows = read_trace(dir + "/trace.csv");
  ASSERT_EQ(static_cast<std::int64_t>(rows.size()), report["periods"].get<std::int64_t>());
  const std::int64_t last_applied = stop - H - R - 1;
  ASSERT_GE(last_applied, 0);
  const auto tau = [&](std::int64_t k) -> const JointVector& { return rows[static_cast<std::size_t>(k)].tau; };
  const JointVector held = tau(last_applied);
  for (int n = 1; n <= H; ++n) EXPECT_TRUE((tau(last_applied + n).array() == held.array()).all()) << n;
  for (int n = H + 1; n <= H + R; ++n) {
    for (int j = 0; j < 4; ++j) {
      const double expected = held(j) * (static_cast<double>(H + R - n) / R);
      EXPECT_NEAR(tau(last_applied + n)(j), expected, 1e-12 * (1.0 + std::abs(expected))) << "n " << n << " joint " << j;
    }
  }
  for (auto k = stop; k < static_cast<std::int64_t>(rows.size()); ++k) {
    ASSERT_TRUE(tau(k).isZero(0.0)) << "period " << k << ": the stop is latched";
  }
  std::printf("[ command loss ] SIGSTOP at ~period %lld, stop latched at period %lld (last command %lld), %lld "
              "periods run\n",
              static_cast<long long>(before), static_cast<long long>(stop), static_cast<long long>(last_applied),
              static_cast<long long>(rows.size()));
}

}  // namespace
}  // namespace scara::test

// Realtime, no standby: the only controller SIGSTOPped for 500 ms. What must hold however slow the
// machine is: the plant holds the last command for H periods, ramps it to zero over R, latches
// the stop (torque off, brakes closed) and says why; after SIGCONT the stop stays latched.
// Exact periods belong to the deterministic tests (LockstepFaults, InprocFaults). Domain 178.
#include <gtest/gtest.h>

#include <sys/wait.h>

#include <chrono>
#include <cmath>
#include <sstream>
#include <thread>

#include "../dds/process.hpp"
#include "fault_support.hpp"

namespace scara::test {
namespace {

std::vector<std::vector<double>> trace_torques(const std::string& path) {
  std::vector<std::vector<double>> rows;
  std::istringstream lines(read_file(path));
  std::string line;
  std::getline(lines, line);
  while (std::getline(lines, line)) {
    std::vector<double> v;
    std::stringstream cells(line);
    for (std::string cell; std::getline(cells, cell, ',');) v.push_back(std::stod(cell));
    if (v.size() == 13) rows.emplace_back(v.begin() + 9, v.end());
  }
  return rows;
}

TEST(CommandLossRealtime, SigstopOfTheOnlyControllerHoldsRampsAndLatchesAStop) {
  const int H = 20, R = 50;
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
  ASSERT_EQ(::kill(controller, SIGSTOP), 0);
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  const auto during = try_json(dir + "/live_plant.json");
  ASSERT_EQ(::kill(controller, SIGCONT), 0);
  EXPECT_NE(dds.wait(150), -1) << "the launcher hung";
  EXPECT_TRUE(nothing_left(groups));

  const auto report = read_json(dir + "/report.json");
  ASSERT_TRUE(report["plant_final_report"].get<bool>()) << read_file(dir + "/launch.log");
  const auto& loss = report["command_loss"];
  ASSERT_TRUE(loss["safe_stop"].get<bool>()) << loss.dump();
  EXPECT_TRUE(report["safe_stop"].get<bool>());
  EXPECT_NE(loss["reason"].get<std::string>().find("no accepted command"), std::string::npos);
  const auto stop = loss["safe_stop_period"].get<std::int64_t>();
  // The silence began after the stop signal was sent (the loop was answered up to `before`) and
  // the stop latches H + R periods after the last applied command.
  EXPECT_GT(stop, before) << "stopped before the controller was";
  if (during.is_object()) EXPECT_LE(stop, during["periods"].get<std::int64_t>() + H + R + 1);
  // At least the stop's own H and R: isolated misses earlier in a loaded run are held too.
  EXPECT_GE(loss["held_periods"].get<int>(), H);
  EXPECT_GE(loss["ramped_periods"].get<int>(), R);

  // The trace (the plant's own decisions): held, ramped to zero, zero to the end.
  const auto tau = trace_torques(dir + "/trace.csv");
  ASSERT_EQ(static_cast<std::int64_t>(tau.size()), report["periods"].get<std::int64_t>());
  const std::int64_t last_applied = stop - H - R - 1;
  ASSERT_GE(last_applied, 0);
  const auto& held = tau[static_cast<std::size_t>(last_applied)];
  for (int n = 1; n <= H; ++n) EXPECT_EQ(tau[static_cast<std::size_t>(last_applied + n)], held) << n;
  for (int n = H + 1; n <= H + R; ++n) {
    for (int j = 0; j < 4; ++j) {
      const double expected = held[static_cast<std::size_t>(j)] * (static_cast<double>(H + R - n) / R);
      EXPECT_NEAR(tau[static_cast<std::size_t>(last_applied + n)][static_cast<std::size_t>(j)], expected,
                  1e-12 * (1.0 + std::abs(expected)))
          << "n " << n << " joint " << j;
    }
  }
  for (std::size_t k = static_cast<std::size_t>(stop); k < tau.size(); ++k) {
    for (const double t : tau[k]) ASSERT_EQ(t, 0.0) << "period " << k << ": the stop is latched";
  }
  std::printf("[ command loss ] SIGSTOP at ~period %lld, stop latched at period %lld (last command %lld), %lld "
              "periods run\n",
              static_cast<long long>(before), static_cast<long long>(stop), static_cast<long long>(last_applied),
              static_cast<long long>(tau.size()));
}

}  // namespace
}  // namespace scara::test

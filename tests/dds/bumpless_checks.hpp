#pragma once
// The bumpless bound of a switch, as the Bumpless tests and the plugin laws' swap tests check it
// (docs/deployment.md "Bumpless under real timing"): the largest |dtau| after it over the laws' own
// level, max(2 p99, max) of |dtau| before and after (the event's smoothness.ratio), at most 1 on
// every joint, with joint 4's stick-slip allowance.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <thread>
#include <cmath>
#include <cstdio>
#include <sstream>
#include <string>
#include <vector>

#include "process.hpp"

namespace scara::test {

// Waits until the plant has run `periods` periods (false on the timeout or when the run ended).
inline bool wait_for_periods(const std::string& dir, std::int64_t periods, double timeout_s, Child& run) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  while (std::chrono::steady_clock::now() < deadline && run.running()) {
    const nlohmann::json live = live_plant(dir);
    if (live.is_object() && live.value("periods", 0) >= periods) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return false;
}

// The applied torque of every period, from trace.csv (t, q1..4, qd1..4, tau1..4).
inline std::vector<std::array<double, 4>> trace_torques(const std::string& path) {
  std::vector<std::array<double, 4>> rows;
  std::istringstream in(read_file(path));
  std::string line;
  std::getline(in, line);  // header
  while (std::getline(in, line)) {
    std::vector<double> values;
    std::stringstream fields(line);
    for (std::string field; std::getline(fields, field, ',');) values.push_back(std::stod(field));
    if (values.size() < 13) continue;
    rows.push_back({values[9], values[10], values[11], values[12]});
  }
  return rows;
}

// Per joint, max |τ(k) − τ(k − 1)| for first ≤ k < last.
inline std::array<double, 4> max_change(const std::vector<std::array<double, 4>>& tau, std::int64_t first, std::int64_t last) {
  std::array<double, 4> worst{};
  for (std::int64_t k = std::max<std::int64_t>(first, 1); k < last && k < static_cast<std::int64_t>(tau.size()); ++k) {
    for (int j = 0; j < 4; ++j) {
      worst[j] = std::max(worst[j], std::abs(tau[static_cast<std::size_t>(k)][j] - tau[static_cast<std::size_t>(k - 1)][j]));
    }
  }
  return worst;
}

// Every event's smoothness.ratio is at most 1 on every joint (null: a level of 0, not expected).
// `joint4_run_level` >= 0: joint 4's stick-slip allowance (docs/deployment.md "Bumpless under real
// timing"): its ratio may exceed 1 only if the largest |dtau| after the switch is no larger than
// joint 4's largest |dtau| anywhere else in the run or in the run's laws applied alone (a
// stick-slip event of the size the laws make on their own), and the test says so.
inline void expect_bumpless(const nlohmann::json& event, const std::string& what, double joint4_run_level = -1.0) {
  const nlohmann::json& s = event["smoothness"];
  ASSERT_TRUE(s.is_object() && s.contains("ratio")) << what << ": not measured\n" << event.dump(1);
  for (std::size_t j = 0; j < 4; ++j) {
    ASSERT_TRUE(s["ratio"][j].is_number()) << what << " joint " << j + 1 << "\n" << event.dump(1);
    const double after = s["max_change_after_switch"][j].get<double>();
    if (j == 3 && joint4_run_level >= 0.0 && s["ratio"][j].get<double>() > 1.0) {
      std::printf("[ bumpless ] %s: joint 4 ratio %.3f, its largest |dtau| %.2f against the run's own %.2f\n",
                  what.c_str(), s["ratio"][j].get<double>(), after, joint4_run_level);
      EXPECT_LE(after, joint4_run_level) << what << " joint 4\n" << event.dump(1);
      continue;
    }
    EXPECT_LE(s["ratio"][j].get<double>(), 1.0) << what << " joint " << j + 1 << ": largest |dtau| " << after
                                                << " against the laws' level " << s["level"][j] << "\n" << event.dump(1);
  }
}

// Joint 4's largest |dtau| over periods 1000 .. end of `kind` applied alone in-process for
// `duration` seconds (its own stick-slip events, docs/deployment.md).
inline double joint4_alone(const std::string& dir, const std::string& kind, const std::string& duration) {
  Child in(inproc(dir + "/alone-" + kind, duration, {"--controller", kind}), dir + "/alone-" + kind + ".log");
  EXPECT_EQ(in.wait(60), 0) << read_file(dir + "/alone-" + kind + ".log");
  const auto tau = trace_torques(dir + "/alone-" + kind + "/trace.csv");
  return max_change(tau, 1000, static_cast<std::int64_t>(tau.size()))[3];
}

// Joint 4's largest |dtau| over periods 1000 .. end, outside [S, S + 500) of every switch S.
inline double joint4_outside_switches(const std::vector<std::array<double, 4>>& tau, const nlohmann::json& events) {
  double worst = 0.0;
  for (std::size_t k = 1000; k < tau.size(); ++k) {
    bool after_switch = false;
    for (const auto& e : events) {
      const std::int64_t at = e["smoothness"].value("switch_period", std::int64_t{-1});
      after_switch = after_switch || (at >= 0 && static_cast<std::int64_t>(k) >= at && static_cast<std::int64_t>(k) < at + 500);
    }
    if (!after_switch) worst = std::max(worst, std::abs(tau[k][3] - tau[k - 1][3]));
  }
  return worst;
}

}  // namespace scara::test

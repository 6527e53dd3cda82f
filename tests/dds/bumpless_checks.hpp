#pragma once
// The bumpless bound of a switch, as the Bumpless tests and the plugin laws' swap tests check it
// (docs/deployment.md "Bumpless under real timing"): the largest |dtau| after it over the laws' own
// level, max(2 p99, max) of |dtau| before and after (the event's smoothness.ratio), at most 1 on
// every joint, with joint 4's stick-slip allowance (joint4_stick_slip_bound).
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
#include "scara/scenario/scenario.hpp"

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

// Joint 4's stick-slip bound, f_s − f_c of the default scenario (84 N·m; docs/deployment.md
// "Bumpless under real timing"). When joint 4 breaks away, its friction falls from f_s towards f_c
// within a period or two, and nothing else on it changes as fast: in one period its velocity moves
// by at most (f_s − f_c) T / I (T = 1 ms, I ≥ 0.05 kg·m², the drive alone), and a law with a
// velocity gain g answers with g (f_s − f_c) T / I, at most f_s − f_c while g ≤ I / T = 50: DSC and
// FADSC have g = c2 = 50 (−c2 S2, S2 = q̇ − α1), CTC K_d M̂₄₄, pd_gravity k_d = 1.5. Quasi-statically
// the breakaway ends where g v* + f_v v* = f_s − f_c, a step of g v* < f_s − f_c in all. Each law
// alone stays within it (Bumpless.EveryLawsOwnJoint4StickSlipStaysWithinTheStickSlipBound); a
// realtime CI swap reached 64.5 N·m. The jolts of the fallback paths this bound is there to catch
// were 152 to 2591 N·m.
inline double joint4_stick_slip_bound() {
  const Scenario scenario = load_scenario_file(kSource + "/deploy/scenarios/default.yaml");
  return scenario.plant.friction.static_[3] - scenario.plant.friction.coulomb[3];
}

// Every event's smoothness.ratio is at most 1 on every joint (null: a level of 0, not expected).
// `joint4_bound` >= 0: joint 4's stick-slip allowance (docs/deployment.md "Bumpless under real
// timing"): the laws' own stick-slip events make joint 4's ratio a coin flip (two events of the same
// size, 1 ± 0.1), so its ratio may exceed 1 only if the largest |dtau| after the switch stays within
// joint4_stick_slip_bound(), and the test says so.
inline void expect_bumpless(const nlohmann::json& event, const std::string& what, double joint4_bound = -1.0) {
  const nlohmann::json& s = event["smoothness"];
  ASSERT_TRUE(s.is_object() && s.contains("ratio")) << what << ": not measured\n" << event.dump(1);
  for (std::size_t j = 0; j < 4; ++j) {
    ASSERT_TRUE(s["ratio"][j].is_number()) << what << " joint " << j + 1 << "\n" << event.dump(1);
    const double after = s["max_change_after_switch"][j].get<double>();
    if (j == 3 && joint4_bound >= 0.0 && s["ratio"][j].get<double>() > 1.0) {
      std::printf("[ bumpless ] %s: joint 4 ratio %.3f, its largest |dtau| %.2f against the stick-slip bound %.2f\n",
                  what.c_str(), s["ratio"][j].get<double>(), after, joint4_bound);
      EXPECT_LE(after, joint4_bound) << what << " joint 4\n" << event.dump(1);
      continue;
    }
    EXPECT_LE(s["ratio"][j].get<double>(), 1.0) << what << " joint " << j + 1 << ": largest |dtau| " << after
                                                << " against the laws' level " << s["level"][j] << "\n" << event.dump(1);
  }
}

}  // namespace scara::test

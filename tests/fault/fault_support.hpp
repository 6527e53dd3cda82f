#pragma once
// Helpers of the fault campaign (label fault, docs/fault-campaign.md): waiting on the run folder's
// files, the trace integrity check ("no valid sample lost"), and the check that no process of a
// run is left behind (every process group gone). Processes are signalled by pid / process group.
#include <gtest/gtest.h>

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <sstream>
#include <string>
#include <vector>

#include "../dds/process.hpp"

namespace scara::test {

inline nlohmann::json try_json(const std::string& path) {
  try {
    return read_json(path);
  } catch (const std::exception&) {
    return nullptr;
  }
}

// Waits until the plant's live status shows `periods` periods; returns that status (null on timeout).
inline nlohmann::json wait_for_periods(const std::string& dir, std::int64_t periods, double timeout_s) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  while (std::chrono::steady_clock::now() < deadline) {
    const auto live = try_json(dir + "/live_plant.json");
    if (live.is_object() && live["periods"].get<std::int64_t>() >= periods) return live;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return nullptr;
}

inline bool group_gone(pid_t pgid) { return ::kill(-pgid, 0) == -1 && errno == ESRCH; }

// Every process the launcher recorded in pids.json (nodes and every controller ever started).
inline std::vector<pid_t> run_pids(const std::string& dir) {
  std::vector<pid_t> pids;
  const auto p = try_json(dir + "/pids.json");
  if (!p.is_object()) return pids;
  for (const char* node : {"monitor", "trajgen", "plant"}) {
    if (p.contains(node) && p[node].is_number()) pids.push_back(p[node].get<pid_t>());
  }
  for (const auto& c : p["controllers"]) pids.push_back(c["pid"].get<pid_t>());
  return pids;
}

// No process group of the run is left (each child leads its own group), nor the launcher's.
inline ::testing::AssertionResult nothing_left(const std::vector<pid_t>& groups) {
  for (int i = 0; i < 100; ++i) {  // a group may take a moment to be reaped after its leader's wait
    bool all = true;
    for (const pid_t g : groups) all = all && group_gone(g);
    if (all) return ::testing::AssertionSuccess();
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  auto failure = ::testing::AssertionFailure() << "process groups left behind:";
  for (const pid_t g : groups) {
    if (!group_gone(g)) failure << " " << g;
  }
  return failure;
}

struct TraceCheck {
  std::int64_t rows = 0;          // complete rows
  bool partial_last = false;      // a trailing partial row (a killed writer)
  std::string problem;            // empty: every row complete, finite, periods 0..rows-1 contiguous
};

// trace.csv: every complete row has 13 finite fields and row i is period i (t = i T); only the
// last line may be partial (and only when `allow_partial_last`).
inline TraceCheck check_trace(const std::string& path, bool allow_partial_last = false, double period_s = 1e-3) {
  TraceCheck c;
  const std::string text = read_file(path);
  std::istringstream in(text);
  std::string line;
  if (!std::getline(in, line) || line != "t,q1,q2,q3,q4,qd1,qd2,qd3,qd4,tau1,tau2,tau3,tau4") {
    c.problem = "missing or wrong header in " + path;
    return c;
  }
  const bool ends_whole = !text.empty() && text.back() == '\n';
  std::vector<std::string> lines;
  while (std::getline(in, line)) lines.push_back(line);
  for (std::size_t i = 0; i < lines.size(); ++i) {
    const bool last = i + 1 == lines.size();
    std::vector<double> v;
    std::stringstream fields(lines[i]);
    std::string field;
    bool ok = true;
    while (std::getline(fields, field, ',')) {
      char* end = nullptr;
      const double x = std::strtod(field.c_str(), &end);
      if (end == field.c_str() || *end != '\0' || !std::isfinite(x)) ok = false;
      v.push_back(x);
    }
    if (last && !ends_whole) {
      c.partial_last = true;
      if (!allow_partial_last) c.problem = "partial last row: '" + lines[i] + "'";
      break;
    }
    if (!ok || v.size() != 13) {
      c.problem = "row " + std::to_string(i) + " is not 13 finite numbers: '" + lines[i] + "'";
      return c;
    }
    if (std::llround(v[0] / period_s) != static_cast<long long>(i)) {
      c.problem = "row " + std::to_string(i) + " is period " + std::to_string(std::llround(v[0] / period_s)) +
                  " (a period missing or repeated before it)";
      return c;
    }
    ++c.rows;
  }
  return c;
}

inline double max_mape(const nlohmann::json& report) {
  double worst = 0.0;
  for (const auto& joint : report["joints"]) worst = std::max(worst, joint["mape"].get<double>());
  return worst;
}

}  // namespace scara::test

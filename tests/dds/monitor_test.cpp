// The monitor end to end (label dds): miss and gap counting against injected faults, the timing
// files and figures of a distributed run, a monitor killed and restarted mid-run, a late watcher.
// Each test has its own DDS domain (140..149); processes are stopped by pid / process group.
// Assertions are about counts and agreement between sources, with wide time windows (2 shared cores).
#include <gtest/gtest.h>

#include <time.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "process.hpp"

namespace scara::test {
namespace {

std::int64_t monotonic_ns() {
  timespec ts{};
  ::clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
}

// The monitor's status.json period (-1 while none).
std::int64_t status_period(const std::string& dir) {
  try {
    return read_json(dir + "/status.json")["period"].get<std::int64_t>();
  } catch (const std::exception&) {
    return -1;
  }
}

bool wait_for_period(const std::string& dir, std::int64_t period, double timeout_s) {
  for (int i = 0; i < static_cast<int>(timeout_s * 100); ++i) {
    if (status_period(dir) >= period) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return false;
}

// Lines of a CSV after the header, and whether each has `fields` fields.
std::vector<std::string> csv_rows(const std::string& path) {
  std::vector<std::string> rows;
  std::istringstream in(read_file(path));
  std::string line;
  std::getline(in, line);
  while (std::getline(in, line)) rows.push_back(line);
  return rows;
}

// The launcher's exit is 0, or the plant stopped safely on divergence: a realtime run on a loaded
// shared 2-core machine can miss enough periods for that (docs/security.md says the same). Either
// way the monitor's figures must be right for the periods that ran.
::testing::AssertionResult ran(int code, const std::string& dir) {
  if (code == 0) return ::testing::AssertionSuccess();
  try {
    const auto r = read_json(dir + "/report.json");
    if (r["diverged"].get<bool>() && r["safe_stop"].get<bool>()) {
      std::printf("[ note ] the plant stopped safely at period %lld (loaded machine); checking those periods\n",
                  static_cast<long long>(r["periods"].get<std::int64_t>()));
      return ::testing::AssertionSuccess();
    }
  } catch (const std::exception&) {
  }
  return ::testing::AssertionFailure() << "launcher exit " << code << "\n" << read_file(dir + "/../launch.log")
                                       << read_file(dir + "/launch.log");
}

double ms(std::int64_t ns) { return static_cast<double>(ns) / 1e6; }

int field_count(const std::string& line) { return static_cast<int>(std::count(line.begin(), line.end(), ',')) + 1; }

// When a SIGSTOPped process was stopped and continued (CLOCK_MONOTONIC).
struct Stall {
  std::int64_t stop_ns = 0, cont_ns = 0;
};

// Once the loop runs and the monitor is at period 500, SIGSTOPs `process` (its pids.json key)
// for `stop_ms` and SIGCONTs it.
::testing::AssertionResult stall_once_running(const std::string& dir, const char* process, int stop_ms, Stall& stall) {
  if (!wait_for_text(dir + "/plant.log", "starting the loop", 60)) {
    return ::testing::AssertionFailure() << "the loop never started\n" << read_file(dir + "/launch.log");
  }
  if (!wait_for_period(dir, 500, 30)) return ::testing::AssertionFailure() << read_file(dir + "/monitor.log");
  const pid_t pid = read_json(dir + "/pids.json")[process].get<pid_t>();
  stall.stop_ns = monotonic_ns();
  if (::kill(pid, SIGSTOP) != 0) return ::testing::AssertionFailure() << "SIGSTOP " << process << " failed";
  std::this_thread::sleep_for(std::chrono::milliseconds(stop_ms));
  stall.cont_ns = monotonic_ns();
  if (::kill(pid, SIGCONT) != 0) return ::testing::AssertionFailure() << "SIGCONT " << process << " failed";
  return ::testing::AssertionSuccess();
}

TEST(DdsMonitor, StalledControllerPlantCountAndMonitorTimelineAgree) {
  const std::string dir = fresh_dir("monitor_stalled_controller");
  Child dds(launch(dir, 140, "realtime", "3"), dir + "/launch.log");
  Stall stall;
  ASSERT_TRUE(stall_once_running(dir, "controller", 60, stall));
  const std::int64_t stop_ns = stall.stop_ns, cont_ns = stall.cont_ns;
  ASSERT_TRUE(ran(dds.wait(120), dir));

  const auto r = read_json(dir + "/report.json");
  const auto& sources = r["deadline_miss_sources"];
  const auto plant = r["deadline_misses"].get<std::int64_t>();
  // The same count from both: the plant's authoritative one and the monitor's located timeline.
  EXPECT_EQ(sources["plant"].get<std::int64_t>(), plant);
  EXPECT_EQ(sources["plant_unlocated"].get<std::int64_t>(), 0);
  EXPECT_EQ(sources["plant_longest_run"].get<std::int64_t>(), r["deadline_miss_detail"]["max_consecutive"].get<std::int64_t>());
  EXPECT_GE(sources["plant_longest_run"].get<std::int64_t>(), 30);
  // deadline_misses.csv holds the same events.
  const auto rows = csv_rows(dir + "/deadline_misses.csv");
  EXPECT_EQ(std::count_if(rows.begin(), rows.end(), [](const std::string& l) { return l.find(",plant") != std::string::npos; }),
            plant);
  // The longest run of plant misses lies in the stall's window (plant send times, CLOCK_MONOTONIC).
  const auto& events = r["miss_timeline"]["events"]["plant"];
  std::int64_t run_start = -1, best_start = -1, best_end = -1, best = 0, previous = -2, run = 0;
  for (std::size_t i = 0; i < events.size(); ++i) {
    const auto period = events[i]["period"].get<std::int64_t>();
    if (period == previous + 1) {
      ++run;
    } else {
      run = 1;
      run_start = static_cast<std::int64_t>(i);
    }
    previous = period;
    if (run > best) {
      best = run;
      best_start = run_start;
      best_end = static_cast<std::int64_t>(i);
    }
  }
  ASSERT_GE(best_start, 0);
  const auto first_ns = events[static_cast<std::size_t>(best_start)]["mono_ns"].get<std::int64_t>();
  const auto last_ns = events[static_cast<std::size_t>(best_end)]["mono_ns"].get<std::int64_t>();
  std::printf("[ stalled controller ] plant %lld misses, longest run %lld; run from %+.1f ms to %+.1f ms after SIGSTOP "
              "(SIGCONT at %+.1f ms)\n",
              static_cast<long long>(plant), static_cast<long long>(best), ms(first_ns - stop_ns),
              ms(last_ns - stop_ns), ms(cont_ns - stop_ns));
  EXPECT_GE(first_ns, stop_ns - 2'000'000);  // the first missed period was sent at most ~1 period before the stop
  EXPECT_LE(first_ns, cont_ns);
  EXPECT_GE(last_ns, cont_ns - 5'000'000);
  EXPECT_LE(last_ns, cont_ns + 100'000'000);  // the controller catches up within a generous window
  EXPECT_EQ(r["complete"], true);
}

// Overload, stated (issue 27 item 3): a monitor that falls further behind than the state
// writer's history (SIGSTOP for 2 s, 2000 periods against 256) loses samples for good. The
// report says `overloaded`, and its figures match the trace: the periods absent from trace.csv
// are exactly trace_rows_missing (count, first, last); the lag reached the writer's history.
TEST(DdsMonitor, AMonitorThatFallsBehindTheHistorySaysOverloadedAndTheTraceAgrees) {
  const std::string dir = fresh_dir("monitor_overloaded");
  Child dds(launch(dir, 229, "realtime", "5"), dir + "/launch.log");
  Stall stall;
  ASSERT_TRUE(stall_once_running(dir, "monitor", 2000, stall));
  const int code = dds.wait(120);
  EXPECT_EQ(code, 1) << "the monitor lost samples: its run record is not complete, the launcher says so";
  EXPECT_NE(read_file(dir + "/monitor.log").find("overloaded: lost samples of"), std::string::npos)
      << read_file(dir + "/monitor.log");
  EXPECT_NE(read_file(dir + "/launch.log").find("lost samples, "), std::string::npos)  // the summary it quotes
      << read_file(dir + "/launch.log");

  const auto r = read_json(dir + "/report.json");
  const auto& o = r["overload"];
  ASSERT_EQ(o["verdict"], "overloaded") << o.dump();
  EXPECT_EQ(r["complete"], false);
  const auto periods = r["periods"].get<std::int64_t>();
  // The trace's rows, by period; the periods without a row.
  std::vector<bool> has_row(static_cast<std::size_t>(periods), false);
  for (const std::string& line : csv_rows(dir + "/trace.csv")) {
    const auto k = static_cast<std::int64_t>(std::llround(std::stod(line.substr(0, line.find(','))) / 1e-3));
    ASSERT_GE(k, 0);
    ASSERT_LT(k, periods);
    has_row[static_cast<std::size_t>(k)] = true;
  }
  std::int64_t missing = 0, first = -1, last = -1;
  for (std::int64_t k = 0; k < periods; ++k) {
    if (has_row[static_cast<std::size_t>(k)]) continue;
    ++missing;
    if (first < 0) first = k;
    last = k;
  }
  EXPECT_GT(missing, 0);
  EXPECT_EQ(o["trace_rows_missing"]["count"].get<std::int64_t>(), missing);
  EXPECT_EQ(o["trace_rows_missing"]["first"].get<std::int64_t>(), first);
  EXPECT_EQ(o["trace_rows_missing"]["last"].get<std::int64_t>(), last);
  EXPECT_EQ(r["coverage"]["not_in_trace"].get<std::int64_t>(), missing);
  // Every missing row is a lost period; the lost periods lie in the stop (after period 500).
  EXPECT_GE(o["lost_periods"]["count"].get<std::int64_t>(), missing);
  EXPECT_LE(o["lost_periods"]["first"].get<std::int64_t>(), first);
  EXPECT_GE(o["lost_periods"]["last"].get<std::int64_t>(), last);
  EXPECT_GE(o["lost_periods"]["first"].get<std::int64_t>(), 500);
  EXPECT_EQ(r["lost_samples"].get<std::int64_t>(),
            o["by_stream"]["state"]["count"].get<std::int64_t>() + o["by_stream"]["reference"]["count"].get<std::int64_t>() +
                o["by_stream"]["decision"]["count"].get<std::int64_t>());
  // It fell behind by the writer's history, no less: what it still got was that old.
  const auto writer_depth = o["writer_history_depth"].get<std::int64_t>();
  EXPECT_EQ(writer_depth, 256);  // deploy/dds/fastdds_profiles.xml state_writer
  EXPECT_GE(o["max_lag_periods"].get<double>(), 0.5 * static_cast<double>(writer_depth)) << o.dump();
  std::printf("[ overloaded monitor ] %lld trace rows missing (%lld..%lld), lost periods %lld (%lld..%lld), lag %.0f "
              "periods, writer history %lld, reader history %lld\n",
              static_cast<long long>(missing), static_cast<long long>(first), static_cast<long long>(last),
              static_cast<long long>(o["lost_periods"]["count"].get<std::int64_t>()),
              static_cast<long long>(o["lost_periods"]["first"].get<std::int64_t>()),
              static_cast<long long>(o["lost_periods"]["last"].get<std::int64_t>()), o["max_lag_periods"].get<double>(),
              static_cast<long long>(writer_depth), static_cast<long long>(o["reader_history_depth"].get<std::int64_t>()));
}

TEST(DdsMonitor, StalledPlantShowsAsLateStateArrivals) {
  const std::string dir = fresh_dir("monitor_stalled_plant");
  Child dds(launch(dir, 141, "realtime", "3"), dir + "/launch.log");
  Stall stall;
  ASSERT_TRUE(stall_once_running(dir, "plant", 100, stall));
  const std::int64_t stop_ns = stall.stop_ns, cont_ns = stall.cont_ns;
  ASSERT_TRUE(ran(dds.wait(120), dir));

  const auto r = read_json(dir + "/report.json");
  EXPECT_GE(r["deadline_miss_sources"]["state_late"].get<std::int64_t>(), 1);
  EXPECT_GE(r["arrivals"]["state"]["interarrival_us"]["max"].get<double>(), 80'000.0);
  EXPECT_GE(r["plant_wake_jitter_us"]["max"].get<double>(), 80'000.0);  // the plant woke ~100 ms late
  EXPECT_EQ(r["deadline_miss_sources"]["state_gap"], 0);  // late, not lost
  // One late arrival carries the stall: it arrived after SIGCONT with an inter-arrival of ~100 ms.
  bool found = false;
  for (const auto& e : r["miss_timeline"]["events"]["state_late"]) {
    const double gap_ms = e["interarrival_ms"].get<double>();
    const auto at = e["mono_ns"].get<std::int64_t>();
    if (gap_ms >= 80.0 && at >= cont_ns - 5'000'000 && at <= cont_ns + 200'000'000) found = true;
  }
  EXPECT_TRUE(found) << r["miss_timeline"]["events"]["state_late"].dump();
  std::printf("[ stalled plant ] state late %lld (max inter-arrival %.1f ms), plant misses %lld, wake jitter max %.1f ms "
              "(stop %.1f ms)\n",
              static_cast<long long>(r["deadline_miss_sources"]["state_late"].get<std::int64_t>()),
              r["arrivals"]["state"]["interarrival_us"]["max"].get<double>() / 1e3,
              static_cast<long long>(r["deadline_misses"].get<std::int64_t>()),
              r["plant_wake_jitter_us"]["max"].get<double>() / 1e3, ms(cont_ns - stop_ns));
}

TEST(DdsMonitor, DistributedRunProducesTheTimingFilesAndFigures) {
  const std::string dir = fresh_dir("monitor_figures");
  Child dds(launch(dir, 142, "realtime", "2"), dir + "/launch.log");
  ASSERT_TRUE(ran(dds.wait(120), dir));
  const auto r = read_json(dir + "/report.json");
  const auto periods = r["periods"].get<std::int64_t>();
  // Every miss has exactly one cause (loop/miss_cause.hpp).
  EXPECT_EQ(r["deadline_miss_causes"]["host"].get<std::int64_t>() + r["deadline_miss_causes"]["loop"].get<std::int64_t>(),
            r["deadline_misses"].get<std::int64_t>());
  // latency_histogram.csv: the monitor's histogram of the plant's per-period latency.
  const auto bins = csv_rows(dir + "/latency_histogram.csv");
  ASSERT_FALSE(bins.empty());
  std::int64_t total = 0;
  for (const auto& line : bins) {
    EXPECT_EQ(field_count(line), 2) << line;
    total += std::atoll(line.substr(line.find(',') + 1).c_str());
  }
  EXPECT_EQ(total, r["monitor_latency_us"]["samples"].get<std::int64_t>());
  // Every answered period but the last (no state follows it to carry its latency). The plant's
  // listener stores a period's latency just after accepting its command, so on a loaded machine
  // the next state may rarely leave before it is stored: allow 1 % of such samples.
  const auto plant_samples = r["loop_latency_us"]["samples"].get<std::int64_t>();
  EXPECT_GE(total, plant_samples - 1 - plant_samples / 100);
  EXPECT_LE(total, plant_samples);
  const double monitor_p50 = r["monitor_latency_us"]["p50"].get<double>();
  const double monitor_p99 = r["monitor_latency_us"]["p99"].get<double>();
  const double plant_p50 = r["loop_latency_us"]["p50"].get<double>();
  // The monitor's histogram is the plant's samples less d of them (the last period's, which no
  // state carries, and on a loaded machine up to 1 % more: the race above), so each of its ranks
  // lies within d ranks of the plant's. At the median, where samples are dense, that is the
  // plant's 1 µs bin when d = 1 (5 % otherwise); in the sparse tail neighbouring samples can be tens
  // of µs apart (seen: monitor p99 185 µs, plant 165.6 µs, d = 1), so p99 is bounded by the plant's
  // range, not by a percentage.
  if (total == plant_samples - 1) {
    EXPECT_NEAR(monitor_p50, plant_p50, 1.0 + 1e-9);
  } else {
    EXPECT_NEAR(monitor_p50, plant_p50, std::max(1.0 + 1e-9, 0.05 * plant_p50));
  }
  EXPECT_GE(monitor_p99 + 1.0 + 1e-9, plant_p50);
  EXPECT_LE(monitor_p99, r["loop_latency_us"]["max"].get<double>() + 1.0 + 1e-9);
  EXPECT_GE(monitor_p99, monitor_p50);
  for (const auto& line : csv_rows(dir + "/deadline_misses.csv")) EXPECT_EQ(field_count(line), 3) << line;
  EXPECT_GT(r["controller_compute_us"]["1"]["samples"].get<std::int64_t>(), 1000);
  EXPECT_GT(r["controller_compute_us"]["1"]["p50"].get<double>(), 0.0);
  EXPECT_EQ(r["plant_wake_jitter_us"]["samples"].get<std::int64_t>(), periods);
  const auto status = read_json(dir + "/status.json");
  EXPECT_EQ(status["state"], "done");
  EXPECT_EQ(status["period"].get<std::int64_t>(), periods - 1);
  // One command draws the timing figures from the saved run folder.
  const std::string figures = dir + "/figures";
  const std::string command = kSource + "/deploy/figures --timing " + dir + " --timing-only --out " + figures +
                              " > " + dir + "/figures.log 2>&1";
  ASSERT_EQ(std::system(command.c_str()), 0) << read_file(dir + "/figures.log");
  for (const char* png : {"latency_histogram.png", "deadline_misses.png"}) {
    const auto path = figures + "/" + png;
    ASSERT_TRUE(std::filesystem::exists(path)) << path;
    EXPECT_GT(std::filesystem::file_size(path), 1000u) << path;
    EXPECT_EQ(read_file(path).substr(1, 3), "PNG") << path;
  }
}

TEST(DdsMonitor, KilledMonitorRestartedMidRunResumesAndSaysWhatIsMissing) {
  const std::string dir = fresh_dir("monitor_restart");
  Child dds(launch(dir, 143, "realtime", "4"), dir + "/launch.log");
  ASSERT_TRUE(wait_for_period(dir, 1000, 60)) << read_file(dir + "/launch.log") << read_file(dir + "/monitor.log");
  const pid_t monitor = read_json(dir + "/pids.json")["monitor"].get<pid_t>();
  ASSERT_EQ(::kill(-monitor, SIGKILL), 0);  // its own process group (the launcher made it a session leader)
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  // The killed monitor's trace is readable to its last complete row.
  const auto before = csv_rows(dir + "/trace.csv");
  ASSERT_GT(before.size(), 500u);
  std::size_t complete_rows = 0;
  for (std::size_t i = 0; i < before.size(); ++i) {
    if (field_count(before[i]) == 13) {
      ++complete_rows;
    } else {
      EXPECT_EQ(i + 1, before.size()) << "only the last row may be partial";
    }
  }
  // Wait a little more than the writers' history (256 periods) so that the restart has a gap.
  std::this_thread::sleep_for(std::chrono::milliseconds(400));
  Child again({kBuild + "/components/nodes/monitor/scara_monitor", "--scenario", kSource + "/deploy/scenarios/default.yaml",
               "--dds-config", kTopics, "--domain", "143", "--out", dir, "--clock", "realtime", "--duration", "4",
               "--resume"},
              dir + "/monitor2.log");
  dds.wait(120);  // the launcher reports the killed monitor as failed; its exit code is not the point
  const int code = again.wait(60);
  ASSERT_NE(code, -1) << read_file(dir + "/monitor2.log");
  const std::string log = read_file(dir + "/monitor2.log");
  EXPECT_NE(log.find("joined late"), std::string::npos) << log;
  EXPECT_NE(log.find("rows kept from the earlier trace"), std::string::npos) << log;
  const auto r = read_json(dir + "/report.json");
  const auto& c = r["coverage"];
  EXPECT_EQ(c["mode"], "resume");
  EXPECT_EQ(c["resumed_rows"].get<std::size_t>(), complete_rows);
  const auto first = c["first_period"].get<std::int64_t>();
  EXPECT_GE(first, static_cast<std::int64_t>(complete_rows));
  EXPECT_NE(log.find("figures start at period " + std::to_string(first)), std::string::npos) << log;
  const auto periods = r["periods"].get<std::int64_t>();
  if (periods != 4000) {
    EXPECT_TRUE(r["diverged"].get<bool>() && r["safe_stop"].get<bool>());  // loaded machine
  }
  const auto gap = r["monitor_lost"]["before_join"].get<std::int64_t>();
  EXPECT_EQ(gap, first - static_cast<std::int64_t>(complete_rows));
  EXPECT_EQ(r["complete"].get<bool>(), gap == 0);
  EXPECT_EQ(c["not_in_trace"].get<std::int64_t>(), periods - c["trace_rows"].get<std::int64_t>());
  // The trace: the old rows, then the new ones from `first` on, in time order, no duplicate, all complete.
  const auto after = csv_rows(dir + "/trace.csv");
  EXPECT_EQ(after.size(), c["trace_rows"].get<std::size_t>());
  // The restarted monitor recorded rows of its own (a deaf one wrote none: CI, stop 22).
  ASSERT_GT(after.size(), complete_rows) << log;
  double previous_t = -1.0;
  for (const auto& line : after) {
    ASSERT_EQ(field_count(line), 13) << line;
    const double t = std::atof(line.c_str());
    EXPECT_GT(t, previous_t);
    previous_t = t;
  }
  // The first new row is the first period it recorded, unless the periods right after it were
  // lost: the restarted monitor runs unplaced (SCHED_OTHER), and beside stress-ng --cpu 2 its
  // data-sharing readers were lapped there (first at 2845, first row at 2899). A row is written
  // only with its state and reference, so each period skipped is a counted lost state or reference.
  const auto first_row = std::llround(std::atof(after[complete_rows].c_str()) * 1e3);
  EXPECT_GE(first_row, first);
  const auto& lost = r["lost_samples_detail"];
  EXPECT_LE(first_row - first, lost["state"].get<std::int64_t>() + lost["reference"].get<std::int64_t>())
      << "periods between the first recorded one and the first row that are not counted as lost";
  EXPECT_EQ(c["metrics_periods"].get<std::size_t>(), after.size());
  std::printf("[ restart ] killed after %zu rows; restarted monitor starts at period %lld (gap %lld periods), "
              "trace %zu rows\n",
              complete_rows, static_cast<long long>(first), static_cast<long long>(gap), after.size());
}

TEST(DdsMonitor, WatcherAttachesLateAndSaysWhereItStarts) {
  const std::string dir = fresh_dir("monitor_watch");
  Child dds(launch(dir + "/run", 144, "realtime", "6"), dir + "/launch.log");
  ASSERT_TRUE(wait_for_period(dir + "/run", 1000, 60)) << read_file(dir + "/launch.log");
  Child watch({"python3", kSource + "/deploy/watch", "--run", dir + "/run", "--out", dir + "/watch", "--build-dir",
               kBuild},
              dir + "/watch.log");
  ASSERT_TRUE(ran(dds.wait(120), dir + "/run"));
  const int watch_code = watch.wait(60);
  if (watch_code == -1) watch.stop();
  ASSERT_EQ(watch_code, 0) << read_file(dir + "/watch.log");
  const std::string log = read_file(dir + "/watch.log");
  EXPECT_NE(log.find("joined late"), std::string::npos) << log;
  const auto w = read_json(dir + "/watch/report.json");
  EXPECT_EQ(w["coverage"]["mode"], "watch");
  const auto first = w["coverage"]["first_period"].get<std::int64_t>();
  EXPECT_GT(first, 500);
  EXPECT_NE(log.find("figures start at period " + std::to_string(first)), std::string::npos) << log;
  EXPECT_FALSE(w["complete"].get<bool>());
  EXPECT_EQ(w["monitor_lost"]["before_join"].get<std::int64_t>(), first);
  const auto periods = w["periods"].get<std::int64_t>();
  // Every period from `first` on is a recorded row or a counted lost sample (a late reader can lose
  // one to the writers' KEEP_LAST history while it catches up; it says so).
  const auto lost = w["lost_samples_detail"]["state"].get<std::int64_t>() +
                    w["lost_samples_detail"]["reference"].get<std::int64_t>();
  EXPECT_GE(w["coverage"]["rows_recorded"].get<std::int64_t>() + lost, periods - first);
  EXPECT_LE(w["coverage"]["rows_recorded"].get<std::int64_t>(), periods - first);
  // Stream gaps count from each stream's first sample, which may be before first_period.
  EXPECT_GE(w["arrivals"]["state"]["gaps"].get<std::int64_t>() + w["arrivals"]["reference"]["gaps"].get<std::int64_t>(),
            lost);
  // The deployment's own monitor is not disturbed by the watcher.
  const auto r = read_json(dir + "/run/report.json");
  EXPECT_TRUE(r["complete"].get<bool>());
  EXPECT_EQ(r["lost_samples"], 0);
  // The watcher's plant-miss timeline covers its window and agrees with the plant's final count.
  EXPECT_EQ(w["deadline_miss_sources"]["plant"].get<std::int64_t>() +
                w["deadline_miss_sources"]["plant_before_join"].get<std::int64_t>(),
            w["deadline_misses"].get<std::int64_t>());
}

}  // namespace
}  // namespace scara::test

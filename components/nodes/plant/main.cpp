// scara_plant: the simulated SCARA arm on DDS; owns the clock of the distributed loop.
// Built on the node skeleton (scara/dds/node_main.hpp): configure → activate → run → stop.
#include <atomic>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include <CLI/CLI.hpp>
#include <spdlog/spdlog.h>

#include "plant_node.hpp"
#include "scara/common/atomic_file.hpp"
#include "scara/dds/node_main.hpp"
#include "scara/dds/realtime.hpp"
#include "scara/dds/signals.hpp"
#include "scara/monitor/report.hpp"  // event_json: the events as report.json writes them

namespace {
using scara::plant_node::ArbitrationEvent;
using scara::plant_node::EventKind;

// The DDS-free live status of the plant (docs/deployment.md): written by a thread of its own,
// never by the loop; written atomically (scara/common/atomic_file.hpp), so a reader never sees half a file.
void write_status(const std::string& path, const scara::plant_node::LiveFigures& f, double period_s, bool realtime,
                  bool final, const std::string& extra) {
  if (path.empty()) return;
  std::string events;
  for (const auto& e : f.events) events += (events.empty() ? "" : ", ") + scara::event_json(e, period_s, realtime).dump();
  std::string ids;
  for (const auto id : f.controllers) ids += (ids.empty() ? "" : ", ") + std::to_string(id);
  std::string states;
  for (const auto& c : f.controller_states) {
    states += fmt::format("{}{{\"id\": {}, \"answers\": {}, \"eligible\": {}, \"demoted\": {}}}", states.empty() ? "" : ", ",
                          c.id, c.answers, c.eligible ? "true" : "false", c.demoted ? "true" : "false");
  }
  const std::string text = fmt::format(
      "{{\"final\": {}, \"periods\": {}, \"sim_time_s\": {:.6f}, \"deadline_misses\": {}, \"active_controller\": {}, "
      "\"served_by_standby\": {}, \"promotion_requests\": {}, \"slew_limited_periods\": {}, \"controllers_seen\": [{}], "
      "\"controller_states\": [{}], \"events\": [{}]{}}}\n",
      final ? "true" : "false", f.periods, f.sim_time_s, f.deadline_misses, f.active_id, f.served_by_standby,
      f.promotion_requests, f.slew_limited_periods, ids, states, events, extra);
  try {
    scara::write_file_atomically(path, text, "live status");
  } catch (const std::exception& error) {
    // The loop goes on without its status file; say so once, not once a second.
    static std::atomic<bool> said{false};
    if (!said.exchange(true)) spdlog::warn("scara_plant: {} (the run goes on; later failures are not logged)", error.what());
  }
}

struct PlantCli {
  scara::dds::CommonOptions common;
  scara::plant_node::Options node;
  double duration_s = 0.0, wake_early_us = 0.0;
  int fifo_priority = 0, cpu = -1;
  bool lock_memory = true, keep_cpu_awake = false;
  std::string status_file;
};

void add_plant_options(CLI::App& app, PlantCli& o) {
  scara::dds::add_common_options(app, o.common, {true, true, true});
  auto& n = o.node;
  app.add_option("--duration", o.duration_s, "simulated seconds (default: the scenario's)")->check(CLI::PositiveNumber);
  app.add_option("--deadline-fraction", n.deadline_fraction,
                 "realtime: a command must arrive within this fraction of the period")
      ->check(CLI::Range(0.05, 0.99));
  app.add_option("--lockstep-timeout", n.lockstep_timeout_s, "lockstep: seconds to wait for one command")
      ->check(CLI::PositiveNumber);
  app.add_option("--discovery-timeout", n.discovery_timeout_s, "seconds to wait for the other nodes")
      ->check(CLI::PositiveNumber);
  app.add_option("--expect-state-readers", n.expect_state_readers, "state readers to wait for")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--expect-metrics-readers", n.expect_metrics_readers, "metrics readers to wait for")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--expect-command-writers", n.expect_command_writers, "command writers to wait for")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--accept-controller", n.accepted_controller_ids,
                 "controller ids whose commands are applied (default: the config's)");
  app.add_option("--active-controller", n.initial_active_id,
                 "the controller id that is active at period 0 (default: the first accepted id)");
  app.add_option("--launched-controllers", n.launched_controller_ids,
                 "lockstep: the controller ids launched with the plant, waited for every period (default: the active)")
      ->delimiter(',');
  app.add_option("--scheduled-swap", n.scheduled_swap_specs,
                 "ID:T:SETTLE: controller ID joins at period round(T / T_s) (lockstep waits for it from there) and "
                 "the plant requests its promotion SETTLE periods later (repeatable; loop/swap_schedule.hpp)");
  app.add_option("--wake-early-us", o.wake_early_us,
                 "realtime: sleep until this many microseconds before each release, then spin to it (0: sleep only)")
      ->check(CLI::Range(0.0, 500.0));
  app.add_option("--slip-after-periods", n.slip_after_periods,
                 "realtime: when the plant wakes this many periods after its release, re-anchor the schedule "
                 "instead of running the overdue periods back to back (0: never)")
      ->check(CLI::Range(0, 1000000));
  app.add_flag("--keep-cpu-awake", o.keep_cpu_awake,
               "realtime: a SCHED_IDLE thread spins on the plant's CPU for the run so that it never goes idle "
               "(scara::dds::KeepCpuAwake)");
  app.add_option("--status-file", o.status_file, "write the live status (JSON) here every 200 ms and at the end");
  app.add_option("--rt-priority", o.fifo_priority, "SCHED_FIFO priority of the loop (0: none)")->check(CLI::Range(0, 99));
  app.add_option("--cpu", o.cpu, "pin the loop thread to this CPU (-1: none)");
  app.add_flag("!--no-mlock", o.lock_memory, "do not mlockall");
}

// Rewrites the status file every 200 ms while the loop runs, from its own thread (never the loop's).
class StatusThread {
 public:
  StatusThread(const scara::plant_node::PlantNode& node, std::string path, double period_s, bool realtime)
      : node_(node), path_(std::move(path)), period_s_(period_s), realtime_(realtime), thread_([this] { loop(); }) {}
  ~StatusThread() { stop(); }
  // The final status, from the run's figures. The periodic writer is stopped first: a live write
  // it had under way would otherwise land after this one and leave a status that is not final
  // (the launcher then takes the plant for lost; seen in Bumpless.FailoverOntoFadsc… in lockstep).
  void write_final(const scara::plant_node::RunFigures& f) {
    stop();
    scara::plant_node::LiveFigures last = node_.live();
    last.periods = static_cast<std::int64_t>(f.periods);
    last.sim_time_s = f.sim_time_s;
    last.deadline_misses = f.decisions.misses;
    last.active_id = f.decisions.final_active_id;
    last.served_by_standby = f.decisions.served_by_standby;
    last.promotion_requests = f.decisions.promotion_requests;
    last.slew_limited_periods = f.decisions.slew_limited_periods;
    last.events = f.decisions.events;
    write_status(path_, last, period_s_, realtime_, true,
                 fmt::format(", \"interrupted\": {}, \"arbitration\": {}", f.interrupted ? "true" : "false",
                             scara::arbitration_json(f.decisions, period_s_, realtime_).dump()));
  }

 private:
  void stop() {
    done_.store(true);
    if (thread_.joinable()) thread_.join();
  }
  void loop() {
    while (!done_.load()) {
      write_status(path_, node_.live(), period_s_, realtime_, false, "");
      for (int i = 0; i < 20 && !done_.load(); ++i) std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
  }
  const scara::plant_node::PlantNode& node_;
  std::string path_;
  double period_s_;
  bool realtime_;
  std::atomic<bool> done_{false};
  std::thread thread_;
};

void log_figures(const scara::plant_node::RunFigures& f, double lockstep_timeout_s) {
  for (const auto& e : f.decisions.events) {
    spdlog::info("scara_plant: {} at period {}: controller {} -> {}, torque step {:.3g}, {} missed periods{}",
                 to_string(e.kind), e.period, e.from, e.to, e.torque_step,
                 e.missed_periods,
                 e.kind == EventKind::kFailover ? fmt::format(", takeover {:.3f} ms", static_cast<double>(e.takeover_ns) / 1e6)
                                                : std::string());
  }
  spdlog::info("scara_plant: {} periods, {} deadline misses ({} host, {} loop), rejected: {} non-finite, {} stale/duplicate, "
               "{} unknown controller, {} late, {} out of range; latency p50 {:.1f} us p99 {:.1f} us max {:.1f} us",
               f.periods, f.decisions.misses, f.miss_causes.host, f.miss_causes.loop, f.decisions.rejected.non_finite, f.decisions.rejected.stale,
               f.decisions.rejected.unknown_controller, f.decisions.rejected.late, f.decisions.rejected.out_of_range, static_cast<double>(f.latency.p50_ns) / 1e3,
               static_cast<double>(f.latency.p99_ns) / 1e3, static_cast<double>(f.latency.max_ns) / 1e3);
  if (f.release_slips > 0) {
    spdlog::warn("scara_plant: the plant woke late {} time(s); its schedule slipped by {} periods in all "
                 "(re-anchored, not run back to back)",
                 f.release_slips, f.slipped_periods);
  }
  if (f.decisions.held_periods + f.decisions.ramped_periods > 0) {
    spdlog::warn("scara_plant: command loss: {} periods held, {} ramped towards zero (hold {}, ramp {})",
                 f.decisions.held_periods, f.decisions.ramped_periods, f.decisions.command_loss.hold_periods,
                 f.decisions.command_loss.ramp_periods);
  }
  if (f.controller_silent) {
    spdlog::error("scara_plant: {} time(s) a launched controller left a period unanswered for {} s (lockstep "
                  "watchdog); the loop went on without it",
                  f.watchdog_expiries, lockstep_timeout_s);
  }
}

// The exit code the figures call for (docs/loop-decisions.md), logged.
int exit_code(const scara::plant_node::RunFigures& f, double period_s) {
  if (f.diverged) {
    spdlog::error("scara_plant: state diverged at t = {:.3f} s: stopped safely, no further torque applied",
                  f.diverged_at_s);
    return scara::dds::kExitSafeStop;
  }
  if (f.decisions.stop_period >= 0) {
    spdlog::error("scara_plant: SAFE STOP at period {} (t = {:.3f} s): no accepted command for {} periods; torque "
                  "off and brakes closed, latched for the rest of the run",
                  f.decisions.stop_period, static_cast<double>(f.decisions.stop_period) * period_s,
                  f.decisions.command_loss.hold_periods + f.decisions.command_loss.ramp_periods);
    return scara::dds::kExitSafeStop;
  }
  if (f.controller_silent) return scara::dds::kExitWatchdog;
  if (f.interrupted) spdlog::warn("scara_plant: stopped by signal after {} periods", f.periods);
  return scara::dds::kExitOk;
}

int run_plant(PlantCli& o) {
  const scara::dds::NodeConfiguration c = scara::dds::configure(o.common);  // configure
  auto& options = o.node;
  options.clock = c.realtime ? scara::plant_node::ClockMode::kRealtime : scara::plant_node::ClockMode::kLockstep;
  options.duration_s = o.duration_s > 0.0 ? o.duration_s : c.scenario.duration_s;
  options.domain = c.domain;
  options.wake_early_s = o.wake_early_us * 1e-6;
  options.faults = c.faults;
  scara::plant_node::PlantNode node(c.scenario, c.config, options);  // activate: entities, then peers
  scara::dds::ShutdownGuard shutdown;  // bounds the teardown below (docs/deployment.md)
  spdlog::info("scara_plant: domain {}, clock {}, {} s, waiting for peers", options.domain, o.common.clock,
               options.duration_s);
  if (!node.wait_for_peers()) {
    return shutdown.done(scara::dds::peers_missing("scara_plant", "the controller, trajgen and monitor did not all appear",
                                                   options.discovery_timeout_s, options.domain));
  }
  if (c.realtime) {
    for (const auto& line : scara::dds::apply_realtime_hygiene({o.lock_memory, o.fifo_priority, o.cpu})) {
      spdlog::info("scara_plant: {}", line);
    }
  }
  std::unique_ptr<scara::dds::KeepCpuAwake> awake;  // for the run only, not during discovery
  if (c.realtime && o.keep_cpu_awake) {
    awake = std::make_unique<scara::dds::KeepCpuAwake>();
    spdlog::info("scara_plant: {}", awake->outcome());
  }
  spdlog::info("scara_plant: peers matched ({} readers of the state, {} of its observer copy), starting the loop",
               node.state_readers(), node.observed_state_readers());
  scara::plant_node::RunFigures f;
  {
    StatusThread status(node, o.status_file, c.scenario.control_period_s, c.realtime);
    f = node.run();  // run
    status.write_final(f);
  }
  log_figures(f, options.lockstep_timeout_s);
  return shutdown.done(exit_code(f, c.scenario.control_period_s));
}

}  // namespace

int main(int argc, char** argv) {
  return scara::dds::node_main<PlantCli>(argc, argv, "scara_plant",
                                         "SCARA plant node: publishes the joint state, applies torque commands",
                                         add_plant_options, run_plant);
}

// scara_monitor: records the distributed loop; writes report.json and trace.csv.
// Built on the node skeleton (scara/dds/node_main.hpp): configure → activate → run → stop.
#include <filesystem>
#include <string>

#include <CLI/CLI.hpp>
#include <fastrtps/config.h>
#include <spdlog/spdlog.h>

#include "monitor_node.hpp"
#include "scara/controller/control_laws.hpp"
#include "scara/dds/node_main.hpp"
#include "scara/dds/signals.hpp"
#include "scara/provenance/gather.hpp"

namespace {

// The command line and start time report.json records, read first thing in main(): node_main's
// run callback is a plain function, so it reaches run_monitor through here.
scara::provenance::ProcessStart process_start;

struct MonitorCli {
  scara::dds::CommonOptions common;
  scara::monitor_node::Options node;
  bool out_given = false;
  double duration_s = 0.0;
  std::string stand_in_from;  // the plant's status file: write the stand-in report, start no DDS entity
};

void add_monitor_options(CLI::App& app, MonitorCli& o) {
  scara::dds::add_common_options(app, o.common, {true, true, false});
  auto& n = o.node;
  n.run.controller = "fadsc";
  n.out_dir = "runs/dds";
  app.add_option("--out", n.out_dir, "output folder for report.json and trace.csv")
      ->each([&o](const std::string&) { o.out_given = true; });
  app.add_option("--controller", n.run.controller, "controller kind (for the report)")
      ->check(CLI::IsMember(scara::control_law_names()));
  app.add_option("--trajectory", n.run.trajectory, "trajectory (for the report)")->check(CLI::IsMember({1, 2}));
  app.add_option("--final-timeout", n.final_timeout_s, "seconds to wait for stragglers after the plant ends")
      ->check(CLI::PositiveNumber);
  app.add_flag("--watch", n.watch,
               "attach to a running deployment (joins late, takes no part in lockstep flow control); "
               "writes its own report into --out (default runs/watch-<domain>)");
  app.add_flag("--resume", n.resume,
               "a restarted monitor: keep the complete rows of --out/trace.csv and append after them");
  app.add_option("--status-every", n.status_every_s, "seconds between status.json rewrites / status lines")
      ->check(CLI::PositiveNumber);
  app.add_option("--duration", o.duration_s, "simulated seconds of the run (for the live view; default: the scenario's)")
      ->check(CLI::PositiveNumber);
  app.add_option("--launch-record", n.launch_record,
                 "deploy/launch's record of the run (launch.json): report.json waits for it after the plant's "
                 "final figures, up to 30 s, and carries the processes' fates, its swaps and the controllers' kinds");
  app.add_option("--stand-in", o.stand_in_from,
                 "the monitor died: write --out/report.json from this plant status file (live_plant.json), the "
                 "complete rows of --out/trace.csv and --launch-record, with the same library; no DDS");
  app.add_option("--fallback-out", n.fallback_dir,
                 "folder for report.json when --out cannot take it (disk full); default: none");
}

int run_monitor(MonitorCli& o) {
  scara::dds::NodeConfiguration c = scara::dds::configure(o.common);
  if (o.duration_s > 0.0) c.scenario.duration_s = o.duration_s;
  auto& options = o.node;
  options.domain = c.domain;
  options.run.clock = o.common.clock;
  options.run.scenario = c.scenario.name;
  options.run.disturbance = o.common.disturbance == "on";
  options.run.provenance = scara::provenance::gather(process_start, o.common.scenario_path, o.common.overrides);
  options.run.provenance.fastdds = FASTRTPS_VERSION_STR;  // the headers it was built against; no Cyclone here
  if (options.watch && !o.out_given) options.out_dir = "runs/watch-" + std::to_string(options.domain);
  if (!o.stand_in_from.empty()) {
    const nlohmann::json plant_status = scara::read_json_file(o.stand_in_from);
    if (plant_status.is_null()) {
      spdlog::warn("scara_monitor: --stand-in {}: missing or not JSON; the stand-in has no plant figures "
                   "(periods 0, arbitration null)", o.stand_in_from);
    }
    const nlohmann::json report = scara::stand_in_report(
        options.run, scara::read_trace(options.out_dir + "/trace.csv"), c.scenario.control_period_s, plant_status,
        options.launch_record.empty() ? nlohmann::json(nullptr) : scara::read_json_file(options.launch_record));
    scara::write_report(options.out_dir + "/report.json", report);  // throws naming the path
    spdlog::info("scara_monitor: wrote the stand-in {}/report.json ({})", options.out_dir, report["note"].get<std::string>());
    return scara::dds::kExitOk;
  }
  std::filesystem::create_directories(options.out_dir);
  scara::monitor_node::MonitorNode node(c.scenario, c.config, options);
  scara::dds::ShutdownGuard shutdown;  // bounds the teardown below (docs/deployment.md)
  spdlog::info("scara_monitor: domain {}, writing to {}", options.domain, options.out_dir);
  const nlohmann::json report = node.run();
  // Said before the summary: deploy/launch quotes the monitor's last line, the summary.
  const nlohmann::json& overload = report["overload"];
  if (overload["verdict"] == "overloaded") {
    spdlog::warn("scara_monitor: overloaded: lost samples of {} periods, {} to {} ({} trace rows missing); it fell up "
                 "to {:.0f} periods behind (too slow, or cut off for longer than the history); the state writer "
                 "keeps {}, this reader {} (docs/fault-campaign.md)",
                 overload["lost_periods"]["count"].get<long long>(), overload["lost_periods"]["first"].get<long long>(),
                 overload["lost_periods"]["last"].get<long long>(),
                 overload["trace_rows_missing"]["count"].get<long long>(), overload["max_lag_periods"].get<double>(),
                 overload["writer_history_depth"].dump(), overload["reader_history_depth"].dump());
  }
  spdlog::info("scara_monitor: {} periods, {} lost samples, {} deadline misses, complete {}",
               report["periods"].get<long long>(), report["lost_samples"].get<long long>(),
               report["deadline_misses"].dump(), report["complete"].get<bool>());
  // An output file that could not be written is logged and in the report.
  if (node.output_failed()) return shutdown.done(scara::dds::kExitOutputFailed);
  if (options.watch) return shutdown.done(scara::dds::kExitOk);  // a watcher's view is partial by design
  return shutdown.done(report["complete"].get<bool>() ? scara::dds::kExitOk : scara::dds::kExitFailed);
}

}  // namespace

int main(int argc, char** argv) {
  process_start = scara::provenance::process_start(argc, argv);
  return scara::dds::node_main<MonitorCli>(argc, argv, "scara_monitor",
                                           "SCARA monitor node: tracking metrics, trace and report of the distributed loop",
                                           add_monitor_options, run_monitor);
}

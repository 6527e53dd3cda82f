// scara_monitor: records the distributed loop; writes report.json and trace.csv.
#include <filesystem>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <spdlog/spdlog.h>

#include "monitor_node.hpp"
#include "scara/dds/signals.hpp"

int main(int argc, char** argv) {
  CLI::App app{"SCARA monitor node: tracking metrics, trace and report of the distributed loop"};
  std::string scenario_path;
  std::string dds_config = "deploy/dds/topics.yaml";
  int domain = -1;
  std::string disturbance = "on";
  scara::monitor_node::Options options;
  options.run.controller = "fadsc";
  options.run.clock = "lockstep";
  options.out_dir = "runs/dds";
  app.add_option("--scenario", scenario_path, "scenario file (.yaml)")->required()->check(CLI::ExistingFile);
  app.add_option("--dds-config", dds_config, "topics/QoS/domain config")->check(CLI::ExistingFile);
  app.add_option("--domain", domain, "DDS domain id (default: the config's)")->check(CLI::Range(0, 232));
  bool out_given = false;
  app.add_option("--out", options.out_dir, "output folder for report.json and trace.csv")
      ->each([&](const std::string&) { out_given = true; });
  app.add_option("--controller", options.run.controller, "controller kind (for the report)")
      ->check(CLI::IsMember({"dsc", "fadsc"}));
  app.add_option("--trajectory", options.run.trajectory, "trajectory (for the report)")->check(CLI::IsMember({1, 2}));
  app.add_option("--clock", options.run.clock, "clock mode (for the report)")
      ->check(CLI::IsMember({"lockstep", "realtime"}));
  app.add_option("--disturbance", disturbance, "on or off (for the report)")->check(CLI::IsMember({"on", "off"}));
  app.add_option("--final-timeout", options.final_timeout_s, "seconds to wait for stragglers after the plant ends")
      ->check(CLI::PositiveNumber);
  app.add_flag("--watch", options.watch,
               "attach to a running deployment (joins late, takes no part in lockstep flow control); "
               "writes its own report into --out (default runs/watch-<domain>)");
  app.add_flag("--resume", options.resume,
               "a restarted monitor: keep the complete rows of --out/trace.csv and append after them");
  app.add_option("--status-every", options.status_every_s, "seconds between status.json rewrites / status lines")
      ->check(CLI::PositiveNumber);
  double duration_s = 0.0;
  app.add_option("--duration", duration_s, "simulated seconds of the run (for the live view; default: the scenario's)")
      ->check(CLI::PositiveNumber);
  app.add_option("--fallback-out", options.fallback_dir,
                 "folder for report.json when --out cannot take it (disk full); default: none");
  std::vector<std::string> overrides;
  app.add_option("--set", overrides, "override a scenario value: dotted.key=value (repeatable)");
  CLI11_PARSE(app, argc, argv);

  scara::dds::install_stop_signals();
  try {
    const scara::dds::DdsConfig config = scara::dds::load_dds_config(dds_config);
    scara::Scenario scenario = scara::load_scenario_file(scenario_path, scara::parse_overrides(overrides));
    if (duration_s > 0.0) scenario.duration_s = duration_s;
    options.domain = scara::dds::resolve_domain(domain, config);
    options.run.scenario = scenario.name;
    options.run.disturbance = disturbance == "on";
    if (options.watch && !out_given) options.out_dir = "runs/watch-" + std::to_string(options.domain);
    std::filesystem::create_directories(options.out_dir);
    scara::monitor_node::MonitorNode node(scenario, config, options);
    scara::dds::ShutdownGuard shutdown;  // bounds the teardown below (docs/deployment.md)
    spdlog::info("scara_monitor: domain {}, writing to {}", options.domain, options.out_dir);
    const nlohmann::json report = node.run();
    spdlog::info("scara_monitor: {} periods, {} lost samples, {} deadline misses, complete {}",
                 report["periods"].get<long long>(), report["lost_samples"].get<long long>(),
                 report["deadline_misses"].dump(), report["complete"].get<bool>());
    if (node.output_failed()) return shutdown.done(6);  // an output file could not be written (logged, and in the report)
    if (options.watch) return shutdown.done(0);  // a watcher's view is partial by design; its report says which part
    return shutdown.done(report["complete"].get<bool>() ? 0 : 1);
  } catch (const std::exception& error) {
    spdlog::error("scara_monitor: {}", error.what());
    return 2;
  }
}

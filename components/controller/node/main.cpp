// scara_controller: a DSC or FADSC tracking controller on DDS; answers each state with a torque.
#include <chrono>
#include <string>
#include <thread>
#include <vector>

#include <CLI/CLI.hpp>
#include <spdlog/spdlog.h>

#include "controller_node.hpp"
#include "scara/dds/signals.hpp"

int main(int argc, char** argv) {
  CLI::App app{"SCARA controller node: answers every joint state with a torque command"};
  std::string scenario_path;
  std::string dds_config = "deploy/dds/topics.yaml";
  std::string disturbance = "on";
  int domain = -1;
  scara::controller_node::Options options;
  app.add_option("--scenario", scenario_path, "scenario file (.yaml)")->required()->check(CLI::ExistingFile);
  app.add_option("--dds-config", dds_config, "topics/QoS/domain config")->check(CLI::ExistingFile);
  app.add_option("--domain", domain, "DDS domain id (default: the config's)")->check(CLI::Range(0, 232));
  app.add_option("--kind", options.kind, "dsc or fadsc")->check(CLI::IsMember({"dsc", "fadsc"}));
  app.add_option("--id", options.controller_id, "controller id carried by every command")->check(CLI::Range(0, 1 << 30));
  app.add_option("--disturbance", disturbance, "on or off (only affects the scenario as loaded)")
      ->check(CLI::IsMember({"on", "off"}));
  app.add_option("--expect-command-readers", options.expect_command_readers, "command readers to wait for")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--discovery-timeout", options.discovery_timeout_s, "seconds to wait for the plant and monitor")
      ->check(CLI::PositiveNumber);
  std::string clock = "lockstep";
  app.add_option("--clock", clock, "the loop's clock (lockstep or realtime): selects the state reader's QoS profile")
      ->check(CLI::IsMember({"lockstep", "realtime"}));
  std::uint64_t promote_after = 0;
  app.add_option("--promote-after", promote_after,
                 "hot swap: once this many states are answered, ask the plant to make this controller active "
                 "(0: never; a standby or the initial active)");
  std::vector<std::string> fault_specs;
  app.add_option("--fault", fault_specs,
                 "injected faults (silent:ID@P+N, nan:ID@P+N, drop-state@P+N, drop-reference@P+N); this controller "
                 "applies the ones that concern it");
  std::vector<std::string> overrides;
  app.add_option("--set", overrides, "override a scenario value: dotted.key=value (repeatable)");
  CLI11_PARSE(app, argc, argv);

  scara::dds::install_stop_signals();
  try {
    const scara::dds::DdsConfig config = scara::dds::load_dds_config(dds_config);
    scara::Scenario scenario = scara::load_scenario_file(scenario_path, scara::parse_overrides(overrides));
    if (disturbance == "off") scara::disable_disturbance(scenario);
    options.domain = scara::dds::resolve_domain(domain, config);
    options.realtime = clock == "realtime";
    options.faults = scara::loop::FaultSchedule::parse(fault_specs);
    scara::controller_node::ControllerNode node(scenario, config, options);
    scara::dds::ShutdownGuard shutdown;  // bounds the teardown below (docs/deployment.md)
    spdlog::info("scara_controller: {} id {} on domain {}, waiting for the plant and monitor", options.kind,
                 options.controller_id, options.domain);
    if (!node.start()) {
      if (scara::dds::stop_requested()) return shutdown.done(0);
      spdlog::error("scara_controller: the plant and monitor did not read our commands within {} s (domain {})",
                    options.discovery_timeout_s, options.domain);
      return shutdown.done(4);
    }
    spdlog::info("scara_controller: ready");
    if (promote_after > 0) {
      while (!scara::dds::stop_requested() && node.commands_sent() < promote_after) {
        std::this_thread::sleep_for(std::chrono::milliseconds(5));
      }
      if (!scara::dds::stop_requested()) {
        node.request_promotion();
        spdlog::info("scara_controller: settled after {} answered states; promotion requested", node.commands_sent());
      }
    }
    scara::dds::wait_for_stop();
    spdlog::info("scara_controller: stopping after {} commands", node.commands_sent());
    return shutdown.done(0);
  } catch (const std::exception& error) {
    spdlog::error("scara_controller: {}", error.what());
    return 2;
  }
}

// scara_trajgen: the desired trajectory on DDS, clocked by the plant's state stream.
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <spdlog/spdlog.h>

#include "scara/dds/signals.hpp"
#include "trajgen_node.hpp"

int main(int argc, char** argv) {
  CLI::App app{"SCARA trajectory generator node: publishes the joint reference"};
  std::string scenario_path;
  std::string dds_config = "deploy/dds/topics.yaml";
  int domain = -1;
  scara::trajgen_node::Options options;
  app.add_option("--scenario", scenario_path, "scenario file (.yaml)")->required()->check(CLI::ExistingFile);
  app.add_option("--dds-config", dds_config, "topics/QoS/domain config")->check(CLI::ExistingFile);
  app.add_option("--domain", domain, "DDS domain id (default: the config's)")->check(CLI::Range(0, 232));
  app.add_option("--trajectory", options.trajectory, "1 = mixed sine, 2 = triangle")->check(CLI::IsMember({1, 2}));
  app.add_option("--expect-reference-readers", options.expect_reference_readers, "reference readers to wait for")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--discovery-timeout", options.discovery_timeout_s, "seconds to wait for controller and monitor")
      ->check(CLI::PositiveNumber);
  std::string clock = "lockstep";
  app.add_option("--clock", clock, "the loop's clock (lockstep or realtime): selects the state reader's QoS profile")
      ->check(CLI::IsMember({"lockstep", "realtime"}));
  std::vector<std::string> overrides;
  app.add_option("--set", overrides, "override a scenario value: dotted.key=value (repeatable)");
  CLI11_PARSE(app, argc, argv);

  scara::dds::install_stop_signals();
  try {
    const scara::dds::DdsConfig config = scara::dds::load_dds_config(dds_config);
    const scara::Scenario scenario = scara::load_scenario_file(scenario_path, scara::parse_overrides(overrides));
    options.domain = scara::dds::resolve_domain(domain, config);
    options.realtime = clock == "realtime";
    scara::trajgen_node::TrajgenNode node(scenario, config, options);
    scara::dds::ShutdownGuard shutdown;  // bounds the teardown below (docs/deployment.md)
    spdlog::info("scara_trajgen: trajectory {} on domain {}, lookahead {}, waiting for readers", options.trajectory,
                 options.domain, config.reference_lookahead);
    if (!node.start()) {
      if (scara::dds::stop_requested()) return shutdown.done(0);
      spdlog::error("scara_trajgen: the controller and monitor did not subscribe within {} s (domain {})",
                    options.discovery_timeout_s, options.domain);
      return shutdown.done(4);
    }
    spdlog::info("scara_trajgen: ready");
    scara::dds::wait_for_stop();
    spdlog::info("scara_trajgen: stopping after {} references", node.published());
    return shutdown.done(0);
  } catch (const std::exception& error) {
    spdlog::error("scara_trajgen: {}", error.what());
    return 2;
  }
}

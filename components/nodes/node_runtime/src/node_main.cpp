#include "scara/dds/node_main.hpp"

#include <exception>

#include <spdlog/spdlog.h>

#include "scara/controller/control_laws.hpp"
#include "scara/dds/signals.hpp"

namespace scara::dds {

void add_common_options(CLI::App& app, CommonOptions& o, CommonOptionSet which) {
  app.add_option("--scenario", o.scenario_path, "scenario file (.yaml)")->required()->check(CLI::ExistingFile);
  app.add_option("--dds-config", o.dds_config, "topics/QoS/domain config (deploy/dds/topics.yaml)")
      ->check(CLI::ExistingFile);
  app.add_option("--domain", o.domain, "DDS domain id (default: the config's)")->check(CLI::Range(0, 232));
  if (which.clock) {
    app.add_option("--clock", o.clock, "the loop's clock: lockstep or realtime")
        ->check(CLI::IsMember({"lockstep", "realtime"}));
  }
  if (which.disturbance) {
    app.add_option("--disturbance", o.disturbance, "on or off (friction and model uncertainty)")
        ->check(CLI::IsMember({"on", "off"}));
  }
  if (which.faults) {
    app.add_option("--fault", o.faults,
                   "injected faults (silent:ID@P+N, nan:ID@P+N, late:ID@P+N, drop-state@P+N, drop-reference@P+N, "
                   "lose-state:ID@P+N; docs/loop-decisions.md)");
  }
  app.add_option("--set", o.overrides, "override a scenario value: dotted.key=value (repeatable)");
}

NodeConfiguration configure(const CommonOptions& o) {
  NodeConfiguration c;
  c.config = load_dds_config(o.dds_config);
  c.scenario = load_scenario_file(o.scenario_path, parse_overrides(o.overrides));
  if (o.disturbance == "off") disable_disturbance(c.scenario);
  c.domain = resolve_domain(o.domain, c.config);
  c.realtime = o.clock == "realtime";
  c.faults = loop::FaultSchedule::parse(o.faults);
  return c;
}

bool load_law_plugins_or_refuse(const char* name, int argc, char** argv) {
  try {
    load_law_plugins(law_plugin_arguments(argc, argv));
    return true;
  } catch (const std::exception& error) {
    spdlog::error("{}: {}", name, error.what());
    return false;
  }
}

void add_law_plugin_option(CLI::App& app, std::vector<std::string>& files) {
  app.add_option("--law-plugin", files,
                 "a control-law plugin (.so built with scara_add_control_law) to load, repeatable; also read from "
                 "SCARA_LAW_PLUGINS (docs/control-laws.md)");
}

int run_node(const char* name, const std::function<int()>& body) {
  install_stop_signals();
  try {
    return body();
  } catch (const std::exception& error) {
    spdlog::error("{}: {}", name, error.what());
    return kExitBadInput;
  }
}

int peers_missing(const char* name, const std::string& what, double timeout_s, int domain) {
  if (stop_requested()) return kExitOk;
  spdlog::error("{}: {} within {} s (domain {})", name, what, timeout_s, domain);
  return kExitNoPeers;
}

}  // namespace scara::dds

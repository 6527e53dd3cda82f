// scara_cyclone_observer: reads every topic of the (Fast DDS) loop over Cyclone DDS and checks
// values and sequence continuity; writes a JSON summary (docs/interop.md). Exit code 0 when the
// summary's "ok" is true, 1 when a check failed, 2 on bad input.
#include <chrono>
#include <fstream>
#include <string>
#include <thread>
#include <vector>

#include <CLI/CLI.hpp>

#include <spdlog/spdlog.h>

#include "observer.hpp"
#include "scara/common/atomic_file.hpp"
#include "scara/dds/node_main.hpp"
#include "scara/dds/clock.hpp"
#include "scara/dds/signals.hpp"
#include "scara/scenario/scenario.hpp"

namespace {

struct ObserverCli {
  std::string dds_config = "deploy/dds/topics.yaml";
  std::string qos_profiles;
  std::string scenario_path;
  std::string out_path;
  int domain = -1;
  double exit_after_final_s = 0.0;
  std::vector<std::string> overrides;
  scara::cyclone_observer::Options options;
};

void add_options(CLI::App& app, ObserverCli& o) {
  app.add_option("--dds-config", o.dds_config, "topics/QoS/domain config")->check(CLI::ExistingFile);
  app.add_option("--qos-profiles", o.qos_profiles,
                 "the XML QoS profiles the topics config names (default: fastdds_profiles.xml beside it)")
      ->check(CLI::ExistingFile);
  app.add_option("--scenario", o.scenario_path, "scenario file (.yaml): its control period checks sim_time_s")
      ->check(CLI::ExistingFile);
  app.add_option("--domain", o.domain, "DDS domain id (default: the config's)")->check(CLI::Range(0, 232));
  app.add_option("--out", o.out_path, "write the JSON summary here (default: stdout only)");
  app.add_option("--max-abs", o.options.max_abs, "plausibility bound on every position, velocity and torque")
      ->check(CLI::PositiveNumber);
  app.add_option("--exit-after-final", o.exit_after_final_s,
                 "end this many seconds after the plant's final Metrics (default: run until SIGTERM/SIGINT)")
      ->check(CLI::PositiveNumber);
  app.add_option("--set", o.overrides, "override a scenario value: dotted.key=value (repeatable)");
}

// Reads every topic until a stop request (or --exit-after-final after the plant's final Metrics).
nlohmann::json observe(const scara::dds::DdsConfig& config, const scara::cyclone::QosProfiles& profiles,
                       const ObserverCli& o) {
  scara::cyclone_observer::Observer observer(config, profiles, o.options);
  if (!observer.subscribe_to_state(30.0)) {
    spdlog::warn("scara_cyclone_observer: no plant metrics writer matched within 30 s; reading the state anyway");
  }
  spdlog::info("scara_cyclone_observer: domain {}, reading every topic", o.options.domain);
  std::int64_t final_at_ns = -1;
  while (!scara::dds::stop_requested()) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
    if (o.exit_after_final_s > 0.0 && observer.final_seen()) {
      if (final_at_ns < 0) final_at_ns = scara::dds::monotonic_ns();
      if (static_cast<double>(scara::dds::monotonic_ns() - final_at_ns) > o.exit_after_final_s * 1e9) break;
    }
  }
  return observer.summary();
}

}  // namespace

int main(int argc, char** argv) {
  // The plugin laws' wire codes are known kinds too (ControllerStatus.kind).
  if (!scara::dds::load_law_plugins_or_refuse("scara_cyclone_observer", argc, argv)) return 2;
  CLI::App app{"SCARA observer on Cyclone DDS: checks every topic of the loop"};
  ObserverCli o;
  std::vector<std::string> law_plugins;
  scara::dds::add_law_plugin_option(app, law_plugins);
  add_options(app, o);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& error) {
    // --help prints its text and is 0; any refused command line is bad input, 2 (docs/exit-codes.md).
    return app.exit(error) == 0 ? 0 : 2;
  }

  scara::dds::install_stop_signals();
  try {
    scara::cyclone::require_cyclone_config();
    const scara::dds::DdsConfig config = scara::dds::load_dds_config(o.dds_config);
    const scara::cyclone::QosProfiles profiles(
        o.qos_profiles.empty() ? scara::cyclone::default_profiles_path(o.dds_config) : o.qos_profiles);
    if (!o.scenario_path.empty()) {
      o.options.period_s =
          scara::load_scenario_file(o.scenario_path, scara::parse_overrides(o.overrides)).control_period_s;
    }
    o.options.domain = scara::dds::resolve_domain(o.domain, config);
    const nlohmann::json summary = observe(config, profiles, o);
    if (!o.out_path.empty()) scara::write_file_atomically(o.out_path, summary.dump(2) + "\n", "--out summary");
    spdlog::info("scara_cyclone_observer: ok {}, every topic {}, gaps {}, out of order {}, non-finite {}, "
                 "implausible {}", summary["ok"].get<bool>(), summary["every_topic_seen"].get<bool>(),
                 summary["gaps"].get<std::uint64_t>(), summary["out_of_order"].get<std::uint64_t>(),
                 summary["non_finite"].get<std::uint64_t>(), summary["implausible"].get<std::uint64_t>());
    return summary["ok"].get<bool>() ? 0 : 1;
  } catch (const std::exception& error) {
    spdlog::error("scara_cyclone_observer: {}", error.what());
    return 2;
  }
}

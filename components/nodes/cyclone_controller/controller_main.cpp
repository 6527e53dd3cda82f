// scara_cyclone_controller: the DSC/FADSC tracking controller on Cyclone DDS, interoperating with
// the Fast DDS plant, trajgen and monitor (docs/interop.md). Same options as scara_controller
// (--fault, --join-at, --promote-after), plus the ownership standby role: --role standby, promoted
// by SIGUSR1.
#include <chrono>
#include <fstream>
#include <string>
#include <thread>
#include <vector>

#include <CLI/CLI.hpp>
#include <spdlog/spdlog.h>

#include "cyclone_controller.hpp"
#include "scara/controller/control_laws.hpp"
#include "scara/dds/node_main.hpp"
#include "scara/dds/signals.hpp"

namespace {

struct CycloneCli {
  scara::dds::CommonOptions common;
  std::string qos_profiles, role = "active";
  std::string summary_path;
  int strength = -1, promoted_strength = -1;
  std::uint64_t promote_after = 0;
  scara::cyclone_controller::Options options;
};

void add_options(CLI::App& app, CycloneCli& o) {
  // The skeleton's shared options, less --clock (the controller answers whatever clock the plant
  // keeps); --fault as scara_controller's (the same runner core applies them).
  scara::dds::add_common_options(app, o.common, {.clock = false, .disturbance = true, .faults = true});
  app.add_option("--qos-profiles", o.qos_profiles,
                 "the XML QoS profiles the topics config names (default: fastdds_profiles.xml beside it)")
      ->check(CLI::ExistingFile);
  app.add_option("--kind", o.options.kind, "control law: " + scara::control_law_list(" | "))
      ->check(CLI::IsMember(scara::control_law_names()));
  app.add_option("--id", o.options.controller_id, "controller id carried by every command")
      ->check(CLI::Range(0, 1 << 30));
  app.add_option("--expect-command-readers", o.options.expect_command_readers, "command readers to wait for")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--discovery-timeout", o.options.discovery_timeout_s, "seconds to wait for the plant and monitor")
      ->check(CLI::PositiveNumber);
  app.add_option("--role", o.role, "active, or standby (warm; promoted by SIGUSR1)")
      ->check(CLI::IsMember({"active", "standby"}));
  app.add_option("--ownership-strength", o.strength, "command writer ownership strength (default: the profile's)")
      ->check(CLI::Range(0, 2147483647));
  app.add_option("--promoted-strength", o.promoted_strength,
                 "EXCLUSIVE ownership: strength after promotion (default: the starting strength + 1000)")
      ->check(CLI::Range(0, 2147483647));
  app.add_option("--join-at", o.options.join_at_s,
                 "a scripted swap's controller: answer states from period round(T / T_s) on, none before "
                 "(docs/deployment.md; the plant requests the promotion)")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--summary", o.summary_path, "write what this controller did as JSON here at exit");
  app.add_option("--promote-after", o.promote_after,
                 "hot swap by plant arbitration: once this many states are answered, ask the plant to make this "
                 "controller (--id) active (0: never)");
}

// Answers until a stop is requested; a SIGUSR1 promotes, --promote-after asks the plant.
void serve(scara::cyclone_controller::CycloneControllerNode& node, const CycloneCli& o) {
  spdlog::info("scara_cyclone_controller: ready ({})", o.role);
  bool promotion_requested = false;
  while (!scara::dds::stop_requested()) {
    // SIGUSR1: the skeleton's operator request (scara::dds::take_operator_request).
    if (scara::dds::take_operator_request()) spdlog::info("scara_cyclone_controller: promoted: {}", node.promote());
    if (o.promote_after > 0 && !promotion_requested && node.commands_sent() >= o.promote_after) {
      node.request_promotion();
      promotion_requested = true;
      spdlog::info("scara_cyclone_controller: settled after {} answered states; promotion requested (id {})",
                   node.commands_sent(), o.options.controller_id);
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  spdlog::info("scara_cyclone_controller: stopping after {} commands", node.commands_sent());
}

int run_controller(CycloneCli& o) {
  scara::cyclone::require_cyclone_config();  // before anything else: no participant without it
  const scara::dds::NodeConfiguration c = scara::dds::configure(o.common);
  const scara::dds::DdsConfig& config = c.config;
  const scara::Scenario& scenario = c.scenario;
  const scara::cyclone::QosProfiles profiles(
      o.qos_profiles.empty() ? scara::cyclone::default_profiles_path(o.common.dds_config) : o.qos_profiles);
  auto& options = o.options;
  options.domain = c.domain;
  options.faults = c.faults;
  if (o.promote_after > 0 && !scara::cyclone_controller::promotion_requests_supported()) {
    throw std::invalid_argument(
        "--promote-after: needs the hot-swap topics of issue 4 (PromotionRequest in idl/scara_msgs.idl), "
        "which this checkout does not have");
  }
  options.role = o.role == "standby" ? scara::cyclone_controller::Role::kStandby : scara::cyclone_controller::Role::kActive;
  if (o.strength >= 0) options.ownership_strength = o.strength;
  if (o.promoted_strength >= 0) options.promoted_strength = o.promoted_strength;
  int rc = 0;
  scara::cyclone_controller::CycloneControllerNode node(scenario, config, profiles, options);
  spdlog::info("scara_cyclone_controller: {} id {} ({}, {} ownership) on domain {}, waiting for the plant and "
               "monitor", options.kind, options.controller_id, o.role,
               node.exclusive_ownership() ? "EXCLUSIVE" : "SHARED", options.domain);
  if (node.start()) {
    serve(node, o);
  } else {
    rc = scara::dds::peers_missing("scara_cyclone_controller", "the plant and monitor did not read our commands",
                                   options.discovery_timeout_s, options.domain);
  }
  if (!o.summary_path.empty()) {
    std::ofstream out(o.summary_path, std::ios::trunc);
    out << node.summary().dump(2) << '\n';
    if (!out) throw std::runtime_error("--summary: cannot write '" + o.summary_path + "'");
  }
  return rc;
}

}  // namespace

int main(int argc, char** argv) {
  return scara::dds::node_main<CycloneCli>(argc, argv, "scara_cyclone_controller",
                                           "SCARA controller node on Cyclone DDS: answers every joint state with a "
                                           "torque command",
                                           add_options, run_controller);
}

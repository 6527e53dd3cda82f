// scara_controller: a DSC or FADSC tracking controller on DDS; answers each state with a torque.
// Built on the node skeleton (scara/dds/node_main.hpp): configure → activate → run → stop.
#include <chrono>
#include <string>
#include <thread>

#include <CLI/CLI.hpp>
#include <spdlog/spdlog.h>

#include "controller_node.hpp"
#include "scara/controller/control_laws.hpp"
#include "scara/dds/node_main.hpp"
#include "scara/dds/signals.hpp"

namespace {

struct ControllerCli {
  scara::dds::CommonOptions common;
  scara::controller_node::Options node;
  std::uint64_t promote_after = 0;
};

void add_controller_options(CLI::App& app, ControllerCli& o) {
  scara::dds::add_common_options(app, o.common, {true, true, true});
  app.add_option("--kind", o.node.kind, "control law: " + scara::control_law_list(" | "))
      ->check(CLI::IsMember(scara::control_law_names()));
  app.add_option("--id", o.node.controller_id, "controller id carried by every command")->check(CLI::Range(0, 1 << 30));
  app.add_option("--expect-command-readers", o.node.expect_command_readers, "command readers to wait for")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--discovery-timeout", o.node.discovery_timeout_s, "seconds to wait for the plant and monitor")
      ->check(CLI::PositiveNumber);
  app.add_option("--join-at", o.node.join_at_s,
                 "a scripted swap's controller: answer states from period round(T / T_s) on, none before "
                 "(docs/deployment.md; the plant requests the promotion)")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--promote-after", o.promote_after,
                 "hot swap: once this many states are answered, ask the plant to make this controller active "
                 "(0: never; a standby or the initial active)");
}

int run_controller(ControllerCli& o) {
  const scara::dds::NodeConfiguration c = scara::dds::configure(o.common);
  auto& options = o.node;
  options.domain = c.domain;
  options.realtime = c.realtime;
  options.faults = c.faults;
  scara::controller_node::ControllerNode node(c.scenario, c.config, options);
  scara::dds::ShutdownGuard shutdown;  // bounds the teardown below (docs/deployment.md)
  spdlog::info("scara_controller: {} id {} on domain {}, waiting for the plant", options.kind,
               options.controller_id, options.domain);
  if (!node.start()) {
    return shutdown.done(scara::dds::peers_missing("scara_controller", "the plant did not read our commands",
                                                   options.discovery_timeout_s, options.domain));
  }
  spdlog::info("scara_controller: ready");
  if (o.promote_after > 0) {
    while (!scara::dds::stop_requested() && node.commands_sent() < o.promote_after) {
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    if (!scara::dds::stop_requested()) {
      node.request_promotion();
      spdlog::info("scara_controller: settled after {} answered states; promotion requested", node.commands_sent());
    }
  }
  // SIGUSR1 (deploy/swap --to-id): ask the plant to make this running controller active.
  while (!scara::dds::stop_requested()) {
    if (scara::dds::take_operator_request()) {
      node.request_promotion();
      spdlog::info("scara_controller: promotion requested on SIGUSR1 after {} answered states", node.commands_sent());
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  if (const auto lost = node.lost_states(); lost.count > 0) {
    const std::string periods = lost.count == 1 ? "period " + std::to_string(lost.first)
                                                : "periods " + std::to_string(lost.first) + " … " +
                                                      std::to_string(lost.first + lost.count - 1);
    spdlog::error("scara_controller {}: lockstep: the state of {} never arrived on {} (the plant re-sends a state "
                  "until every expected answer is in, and had given up on this controller); a lockstep run cannot "
                  "go on without it, stopping after {} commands",
                  options.controller_id, periods, node.state_topic_name(), node.commands_sent());
    return shutdown.done(scara::dds::kExitLostSample);
  }
  spdlog::info("scara_controller: stopping after {} commands ({} command readers ever matched)", node.commands_sent(),
               node.command_readers_ever_matched());
  return shutdown.done(scara::dds::kExitOk);
}

}  // namespace

int main(int argc, char** argv) {
  return scara::dds::node_main<ControllerCli>(argc, argv, "scara_controller",
                                              "SCARA controller node: answers every joint state with a torque command",
                                              add_controller_options, run_controller);
}

// scara_trajgen: the desired trajectory on DDS, clocked by the plant's state stream.
// Built on the node skeleton (scara/dds/node_main.hpp): configure → activate → run → stop.
#include <string>

#include <CLI/CLI.hpp>
#include <spdlog/spdlog.h>

#include "scara/dds/node_main.hpp"
#include "scara/dds/signals.hpp"
#include "trajgen_node.hpp"

namespace {

struct TrajgenCli {
  scara::dds::CommonOptions common;
  scara::trajgen_node::Options node;
};

void add_trajgen_options(CLI::App& app, TrajgenCli& o) {
  scara::dds::add_common_options(app, o.common, {true, false, false});
  app.add_option("--trajectory", o.node.trajectory, "1 = mixed sine, 2 = triangle")->check(CLI::IsMember({1, 2}));
  app.add_option("--expect-reference-readers", o.node.expect_reference_readers, "reference readers to wait for")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--discovery-timeout", o.node.discovery_timeout_s, "seconds to wait for controller and monitor")
      ->check(CLI::PositiveNumber);
}

int run_trajgen(TrajgenCli& o) {
  const scara::dds::NodeConfiguration c = scara::dds::configure(o.common);
  auto& options = o.node;
  options.domain = c.domain;
  options.realtime = c.realtime;
  scara::trajgen_node::TrajgenNode node(c.scenario, c.config, options);
  scara::dds::ShutdownGuard shutdown;  // bounds the teardown below (docs/deployment.md)
  spdlog::info("scara_trajgen: trajectory {} on domain {}, lookahead {}, waiting for readers", options.trajectory,
               options.domain, c.config.reference_lookahead);
  if (!node.start()) {
    return shutdown.done(scara::dds::peers_missing("scara_trajgen", "the controller and monitor did not subscribe",
                                                   options.discovery_timeout_s, options.domain));
  }
  spdlog::info("scara_trajgen: ready");
  scara::dds::wait_for_stop();
  // Within the launcher's grace (5 s) and before the shutdown guard's budget starts.
  const bool flushed = node.flush(1.0);
  spdlog::info("scara_trajgen: stopping after {} references{}", node.published(),
               flushed ? "" : " (not every reader acknowledged them within 1 s)");
  return shutdown.done(scara::dds::kExitOk);
}

}  // namespace

int main(int argc, char** argv) {
  return scara::dds::node_main<TrajgenCli>(argc, argv, "scara_trajgen",
                                           "SCARA trajectory generator node: publishes the joint reference",
                                           add_trajgen_options, run_trajgen);
}

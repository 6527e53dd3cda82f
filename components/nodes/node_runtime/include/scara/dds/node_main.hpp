#pragma once
/// The skeleton every node's main is built on: one lifecycle for every process of the deployment,
/// after Orocos RTT's configure / start / update / stop hooks, so a deployer starts, stops and
/// replaces them uniformly:
///
///   configure   the options every node shares (--scenario, --dds-config, --domain, --clock,
///               --disturbance, --set, --fault), then deploy/dds/topics.yaml and the scenario,
///               loaded and checked before any DDS entity exists (an error names the input: exit 2);
///   activate    the node's constructor creates its entities (throws loudly); it then waits for its
///               peers (exit 4 when they do not appear);
///   run         the node's own loop; it returns its exit code (table below, docs/loop-decisions.md);
///   stop        SIGINT / SIGTERM ask for it (stop_requested()); the ShutdownGuard bounds the
///               teardown, RAII deletes the entities.

#include <functional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "scara/dds/config.hpp"
#include "scara/dds/signals.hpp"
#include "scara/loop/fault_schedule.hpp"
#include "scara/scenario/scenario.hpp"

namespace scara::dds {

/// Named exit codes, the same for every node (one table: docs/loop-decisions.md).
enum ExitCode : int {
  kExitOk = 0,
  kExitFailed = 1,         ///< deploy/launch: a process failed or the run was interrupted
  kExitBadInput = kShutdownGuardErrorExit,  ///< command line, scenario, topics.yaml or fault spec refused
  kExitSafeStop = 3,       ///< divergence or a latched command-loss stop
  kExitNoPeers = 4,        ///< discovery timeout
  kExitWatchdog = 5,       ///< lockstep: a launched controller left a period unanswered
  kExitOutputFailed = 6,   ///< monitor: its output could not be written
  kExitLostSample = 7,     ///< lockstep: a state never reached this controller (it names the periods)
  kExitShutdownHung = kShutdownWatchdogExit,  ///< the shutdown guard ended a teardown that hung
};

/// The options every node shares.
struct CommonOptions {
  std::string scenario_path;
  std::string dds_config = "deploy/dds/topics.yaml";
  int domain = -1;
  std::string clock = "lockstep";
  std::string disturbance = "on";
  std::vector<std::string> overrides;
  std::vector<std::string> faults;
};

/// Which of the shared options a node takes (all of them take --scenario, --dds-config, --domain, --set).
struct CommonOptionSet {
  bool clock = true;
  bool disturbance = true;
  bool faults = false;
};

void add_common_options(CLI::App& app, CommonOptions& options, CommonOptionSet which = {});

/// What configure() loaded.
struct NodeConfiguration {
  DdsConfig config;
  Scenario scenario;
  int domain = 0;
  bool realtime = false;
  loop::FaultSchedule faults;
};

/// Loads and checks topics.yaml, the scenario (with --set and --disturbance) and the fault specs.
/// Throws (ConfigError, ScenarioError, std::invalid_argument) naming the input and the rule.
NodeConfiguration configure(const CommonOptions& options);

/// Installs the stop signals, runs `body`, and turns an exception into a logged error naming the
/// node and kExitBadInput. Call it before any thread exists (signals are blocked in new threads).
int run_node(const char* name, const std::function<int()>& body);

/// Loads the control-law plugins of SCARA_LAW_PLUGINS and of every --law-plugin FILE in argv (it
/// must come first: the --kind choices are built from the registry). On a refused plugin logs
/// "<name>: law plugin FILE: <what is wrong>" and returns false (the main exits kExitBadInput).
bool load_law_plugins_or_refuse(const char* name, int argc, char** argv);
/// Declares --law-plugin FILE (repeatable) so that --help shows it and the parser accepts it.
void add_law_plugin_option(CLI::App& app, std::vector<std::string>& files);

/// The whole of a node's main: parse the command line into `Cli` (add_options declares it), then
/// run_node(name, run). CLI11 prints --help (exit 0) and the error of a refused command line,
/// which is bad input: kExitBadInput, like every other refusal (docs/exit-codes.md).
template <typename Cli>
int node_main(int argc, char** argv, const char* name, const char* description,
              void (*add_options)(CLI::App&, Cli&), int (*run)(Cli&)) {
  if (!load_law_plugins_or_refuse(name, argc, argv)) return kExitBadInput;
  CLI::App app{description};
  Cli cli;
  std::vector<std::string> law_plugins;  // loaded above; declared so that the parser accepts it
  add_law_plugin_option(app, law_plugins);
  add_options(app, cli);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& error) {
    return app.exit(error) == 0 ? kExitOk : kExitBadInput;
  }
  return run_node(name, [&] { return run(cli); });
}

/// Activation failed: the peers did not appear. kExitOk when a stop was asked for meanwhile (not an
/// error); otherwise logs "<name>: <what> within <timeout> s (domain <domain>)" and returns
/// kExitNoPeers.
int peers_missing(const char* name, const std::string& what, double timeout_s, int domain);

}  // namespace scara::dds

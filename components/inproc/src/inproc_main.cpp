// scara_inproc: one closed-loop run with every core in this process and no middleware.
// Writes OUT/report.json and OUT/trace.csv and prints a short summary. Used by
// `deploy/launch --inproc` and by the tests as the reference the distributed modes must match.
// Controllers: id 1 is the active (--controller), ids 2.. the --standby ones in order, then one id
// per --swap-at T:KIND (it joins at period round(T / T_s) and asks for promotion --settle periods
// later), the same ids deploy/launch gives them over DDS. --fault SPEC injects faults by period
// (scara/loop/fault_schedule.hpp), with the same syntax and effect as over DDS in lockstep.
// --check validates all of it and prints the resolved run as JSON instead of running (deploy/launch
// calls it before it starts any process, in both modes).

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <spdlog/spdlog.h>
#include "scara/controller/control_laws.hpp"

#include "scara/inproc/closed_loop.hpp"
#include "scara/loop/swap_schedule.hpp"
#include "scara/monitor/report.hpp"
#include "scara/provenance/gather.hpp"
#include "scara/scenario/factory.hpp"
#include "scara/scenario/scenario.hpp"

namespace {

struct Options {
  std::string scenario = "default", scenario_dir = "deploy/scenarios", controller = "fadsc", out = "runs/inproc";
  std::string disturbance = "on";
  std::vector<std::string> law_plugins;  // loaded before parsing (main); declared so that the parser takes it
  bool list_laws = false, check_only = false;
  int trajectory = 1;
  double duration_s = 0.0;
  bool quiet = false;
  bool no_trace = false;  // report.json only (studies: deploy/sweep runs thousands)
  int settle = 1000;
  std::vector<std::string> overrides, standbys, swaps, faults;
};

struct Swap {
  double at_s = 0.0;
  std::string kind;
};

Swap parse_swap(const std::string& text) {
  const auto colon = text.find(':');
  const auto fail = [&](const std::string& rule) {
    throw std::invalid_argument("--swap-at '" + text + "': " + rule + " (form: T:KIND, e.g. 3.0:dsc)");
  };
  if (colon == std::string::npos) fail("no ':KIND'");
  Swap swap;
  try {
    std::size_t used = 0;
    swap.at_s = std::stod(text.substr(0, colon), &used);
    if (used != colon) fail("T must be a number of seconds");
  } catch (const std::logic_error&) {
    fail("T must be a number of seconds");
  }
  if (!(swap.at_s >= 0.0) || !std::isfinite(swap.at_s)) fail("T must be finite and >= 0");
  swap.kind = text.substr(colon + 1);
  if (scara::find_control_law(swap.kind) == nullptr) fail("KIND must be one of " + scara::control_law_list());
  return swap;
}

void print_summary(const scara::RunDescription& run, const scara::LoopResult& result, const std::string& out_dir,
                   bool wrote_trace) {
  std::printf("scenario %s, controller %s, trajectory %d, disturbance %s, clock %s: %lld periods\n",
              run.scenario.c_str(), run.controller.c_str(), run.trajectory, run.disturbance ? "on" : "off",
              run.clock.c_str(), static_cast<long long>(result.periods));
  if (result.diverged) std::printf("  DIVERGED at t = %.3f s (plant state left its bounds)\n", result.diverged_at_s);
  const scara::loop::DecisionRecord& d = result.decisions;
  if (d.misses > 0) {
    std::printf("  %llu periods without an accepted command (held %llu, ramped %llu)\n",
                static_cast<unsigned long long>(d.misses), static_cast<unsigned long long>(d.held_periods),
                static_cast<unsigned long long>(d.ramped_periods));
  }
  if (d.stop_period >= 0) {
    std::printf("  SAFE STOP (command loss) latched at period %lld: torque off from there on\n",
                static_cast<long long>(d.stop_period));
  }
  for (const auto& e : d.events) {
    std::printf("  %s at period %lld: id %d -> id %d, torque step %.4g\n",
                e.kind == scara::loop::EventKind::kSwap ? "swap" : "failover", static_cast<long long>(e.period),
                e.from, e.to, e.torque_step);
  }
  // Tracking (the paper's Tables 2 and 3), then what it costs the drives: RMS torque and the
  // torque's total variation per second (chattering), N·m (N for joint 3).
  std::printf("  joint      MAPE          IAE       IAE/T     tau RMS   tau TV/s\n");
  const scara::JointVector mean = result.metrics.iae_mean();
  const scara::JointVector rms = result.effort.rms();
  const scara::JointVector tv = result.effort.total_variation_per_s();
  for (int j = 0; j < scara::kJointCount; ++j) {
    std::printf("  %d     %9.5f    %9.5f   %9.5f  %9.3f  %9.1f\n", j + 1, result.metrics.mape()(j), result.metrics.iae()(j),
                mean(j), rms(j), tv(j));
  }
  if (wrote_trace) {
    std::printf("  wrote %s/report.json and %s/trace.csv\n", out_dir.c_str(), out_dir.c_str());
  } else {
    std::printf("  wrote %s/report.json (no trace: --no-trace)\n", out_dir.c_str());
  }
}

// The in-process loop's run figures: what scara_plant publishes in its final Metrics, without the
// figures only a clock has (loop/run_figures.hpp).
scara::loop::RunFigures figures_of(const scara::LoopResult& result, const scara::ScaraPlant& plant) {
  scara::loop::RunFigures f;
  f.clock = scara::loop::RunClock::kInProcess;
  f.periods = static_cast<std::uint64_t>(result.periods);
  f.decisions = result.decisions;
  f.diverged = result.diverged;
  f.diverged_at_s = result.diverged_at_s;
  f.safe_stop = result.diverged || result.decisions.stop_period >= 0;
  f.plant_solver_fallbacks = plant.fallback_steps();
  f.torque_rate_limited_periods = plant.rate_limited_periods();
  f.miss_causes.loop = result.decisions.misses;  // no clock: every miss is the loop's (loop/miss_cause.hpp)
  return f;
}

// Everything a run is made of, built and checked before anything is written: the scenario with
// its overrides, the controllers with their ids, the loop's decisions and faults. `--check` stops
// here; a run goes on from the same object, so a check and a run refuse exactly the same inputs.
struct PreparedRun {
  scara::Scenario scenario;
  double duration_s = 0.0;
  double period_s = 0.0;
  std::int64_t periods = 0;
  std::vector<std::unique_ptr<scara::TrackingController>> owned;
  std::vector<scara::LoopController> controllers;
  std::vector<std::string> kinds;  // per controller, in id order
  scara::ControllerKinds kinds_by_id() const {
    scara::ControllerKinds by_id;
    for (std::size_t i = 0; i < controllers.size(); ++i) by_id[controllers[i].id] = kinds[i];
    return by_id;
  }
  std::vector<Swap> swaps;         // --swap-at, parsed, in command-line order
  scara::LoopDecisions decisions;
};

PreparedRun prepare(const Options& o) {
  PreparedRun p;
  p.scenario = scara::load_scenario_file(scara::resolve_scenario_path(o.scenario, o.scenario_dir),
                                         scara::parse_overrides(o.overrides));
  if (o.disturbance == "off") scara::disable_disturbance(p.scenario);
  p.duration_s = o.duration_s > 0.0 ? o.duration_s : p.scenario.duration_s;
  p.period_s = p.scenario.control_period_s;
  p.periods = scara::period_count(p.duration_s, p.period_s);

  // Controllers and their ids, as deploy/launch numbers them.
  const auto add = [&](const std::string& kind, std::int64_t first_period, std::int64_t promote_at) {
    p.owned.push_back(scara::make_controller(kind, p.scenario));
    p.kinds.push_back(kind);
    p.controllers.push_back({static_cast<std::int32_t>(p.controllers.size() + 1), p.owned.back().get(), first_period,
                             promote_at});
  };
  add(o.controller, 0, -1);
  for (const std::string& kind : o.standbys) add(kind, 0, -1);
  for (const std::string& text : o.swaps) {
    const Swap swap = parse_swap(text);
    p.swaps.push_back(swap);
    const scara::loop::ScheduledSwap periods_of = scara::loop::schedule_swap(
        static_cast<std::int32_t>(p.controllers.size() + 1), swap.at_s, o.settle, p.period_s);
    add(swap.kind, periods_of.join_period, periods_of.promote_period);
  }
  p.decisions = scara::make_loop_decisions(p.scenario, p.controllers, scara::loop::FaultSchedule::parse(o.faults));
  return p;
}

// --check: the resolved run as one JSON object on stdout (the launcher takes the duration from it
// for its wall-clock deadline); nothing is written.
int check(const Options& o) {
  const PreparedRun p = prepare(o);
  scara::ScaraPlant plant(p.scenario.plant);  // its constructor checks the plant's parameters too
  (void)scara::make_trajectory(o.trajectory, p.scenario);
  // The one parse of --swap-at and --fault (deploy/launch takes them from here, never parses them).
  nlohmann::json swaps = nlohmann::json::array();
  for (const Swap& swap : p.swaps) swaps.push_back({{"at_s", swap.at_s}, {"kind", swap.kind}});
  nlohmann::json controllers = nlohmann::json::array();
  for (std::size_t i = 0; i < p.controllers.size(); ++i) {
    controllers.push_back({{"id", p.controllers[i].id},
                           {"kind", p.kinds[i]},
                           {"first_period", p.controllers[i].first_period},
                           {"promote_at", p.controllers[i].promote_at}});
  }
  const nlohmann::json resolved = {{"scenario", p.scenario.name},
                                   {"scenario_file", p.scenario.source_path},
                                   {"duration_s", p.duration_s},
                                   {"control_period_s", p.period_s},
                                   {"periods", p.periods},
                                   {"trajectory", o.trajectory},
                                   {"disturbance", o.disturbance},
                                   {"controllers", controllers},
                                   {"swaps", swaps},
                                   {"faults", p.decisions.faults.specs()}};
  std::printf("%s\n", resolved.dump().c_str());
  return 0;
}

int run(const Options& o, const scara::provenance::ProcessStart& start) {
  PreparedRun p = prepare(o);
  // --check accepts it: the launcher checks a multi-process run's faults with --check.
  if (const scara::loop::Fault* link = p.decisions.faults.link_fault()) {
    throw std::invalid_argument("--fault '" + scara::loop::to_string(*link) +
                                "': a sample lost on the DDS link, which the in-process loop does not have "
                                "(run it with --clock lockstep or realtime; drop-state@P+N is its in-process kin)");
  }
  // Hashed now, as loaded (not after a run the file may have been edited during); no middleware linked.
  const scara::Provenance provenance = scara::provenance::gather(start, p.scenario.source_path, o.overrides);
  const scara::Scenario& scenario = p.scenario;
  const double period_s = p.period_s;

  std::filesystem::create_directories(o.out);
  scara::ScaraPlant plant(scenario.plant);
  const scara::TrajectoryGenerator reference = scara::make_trajectory(o.trajectory, scenario);
  std::optional<scara::TraceWriter> trace;
  if (!o.no_trace) trace.emplace(o.out + "/trace.csv");
  const std::function<void(const scara::LoopSample&)> record = [&](const scara::LoopSample& s) {
    trace->write(s.time_s, s.state->position, s.reference->position, *s.torque);
  };
  const scara::LoopResult result =
      scara::run_closed_loop(plant, p.controllers, p.decisions, reference, scenario.initial_state, period_s,
                             p.periods, trace ? record : std::function<void(const scara::LoopSample&)>{});
  if (trace) trace->flush();

  const scara::RunDescription run{scenario.name, o.controller, o.trajectory, "inproc", o.disturbance == "on",
                                  provenance};
  nlohmann::json report = scara::make_report(run, result.metrics, result.effort, result.periods);
  const scara::loop::RunFigures figures = figures_of(result, plant);
  scara::add_run_figures(report, &figures, period_s, p.kinds_by_id(), "the in-process loop");
  report["adaptive_weight_norm"] = result.adaptive_weight_norm;
  report["faults"] = p.decisions.faults.specs();
  scara::write_report(o.out + "/report.json", report);
  if (!o.quiet) print_summary(run, result, o.out, !o.no_trace);
  return result.diverged || result.decisions.stop_period >= 0 ? 3 : 0;
}

// Every option of scara_inproc (the registry is loaded first: --controller lists plugin laws too).
void add_options(CLI::App& app, Options& o) {
  app.add_option("--law-plugin", o.law_plugins,
                 "a control-law plugin (.so built with scara_add_control_law) to load, repeatable; also read from "
                 "SCARA_LAW_PLUGINS (docs/control-laws.md)");
  app.add_option("--scenario", o.scenario, "scenario name (in --scenario-dir) or path to a .yaml");
  app.add_option("--scenario-dir", o.scenario_dir, "folder of scenario files");
  app.add_option("--controller", o.controller, "the active controller (id 1): " + scara::control_law_list(" | "))
      ->check(CLI::IsMember(scara::control_law_names()));
  app.add_option("--standby", o.standbys, "a standby controller (ids 2..; repeatable): " + scara::control_law_list(" | "))
      ->check(CLI::IsMember(scara::control_law_names()));
  app.add_option("--swap-at", o.swaps, "T:KIND: a KIND controller joins at sim time T and takes over once settled "
                                       "(repeatable)");
  app.add_option("--settle", o.settle, "periods a swapped-in controller answers before it asks for promotion")
      ->check(CLI::PositiveNumber);
  app.add_option("--fault", o.faults, "silent:ID@P+N, nan:ID@P+N, late:ID@P+N, drop-state@P+N, drop-reference@P+N, lose-state:ID@P+N (DDS only; "
                 "repeatable)");
  app.add_option("--trajectory", o.trajectory, "1 = mixed sine, 2 = triangle")->check(CLI::IsMember({1, 2}));
  app.add_option("--duration", o.duration_s, "simulated seconds (default: the scenario's)")->check(CLI::PositiveNumber);
  app.add_option("--out", o.out, "output folder for report.json and trace.csv");
  app.add_option("--disturbance", o.disturbance, "on: friction and model uncertainty as in the scenario; off: none")
      ->check(CLI::IsMember({"on", "off"}));
  app.add_flag("--quiet", o.quiet, "print nothing on success");
  app.add_flag("--no-trace", o.no_trace, "write report.json only, no trace.csv (deploy/sweep)");
  app.add_option("--set", o.overrides, "override a scenario value: dotted.key=value (repeatable)");
  app.add_flag("--list-control-laws", o.list_laws,
               "print every registered control law, one per line: name, tab, what it is (the launcher's list)");
  app.add_flag("--check", o.check_only,
               "validate the scenario, every --set and the other options with the run's own checks, print the "
               "resolved run (duration, periods, controllers) as JSON on stdout and exit 0; or print the error "
               "naming file, key and rule and exit 2. Writes nothing");
}

}  // namespace

int main(int argc, char** argv) {
  const scara::provenance::ProcessStart start = scara::provenance::process_start(argc, argv);  // once, first
  try {
    scara::load_law_plugins(scara::law_plugin_arguments(argc, argv));  // before the --controller choices
  } catch (const std::exception& error) {
    std::fprintf(stderr, "scara_inproc: %s\n", error.what());
    return 2;
  }
  CLI::App app{"SCARA closed loop, all cores in one process (no DDS)"};
  Options o;
  add_options(app, o);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& error) {
    // --help prints its text and is 0; any refused command line is bad input, 2 (docs/exit-codes.md).
    return app.exit(error) == 0 ? 0 : 2;
  }
  if (o.list_laws) {
    for (const scara::ControlLaw& law : scara::control_laws()) {
      std::printf("%.*s\t%.*s\n", static_cast<int>(law.name.size()), law.name.data(), static_cast<int>(law.title.size()),
                  law.title.data());
    }
    return 0;
  }
  if (o.check_only) {
    try {
      return check(o);
    } catch (const std::exception& error) {
      std::fprintf(stderr, "scara_inproc --check: %s\n", error.what());
      return 2;
    }
  }
  try {
    return run(o, start);
  } catch (const std::exception& error) {
    spdlog::error("{}", error.what());
    return 2;
  }
}

// scara_inproc: one closed-loop run with every core in this process and no middleware.
// Writes OUT/report.json and OUT/trace.csv and prints a short summary. Used by
// `deploy/launch --inproc` and by the tests as the reference the distributed modes must match.

#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <spdlog/spdlog.h>

#include "scara/inproc/closed_loop.hpp"
#include "scara/monitor/report.hpp"
#include "scara/scenario/factory.hpp"
#include "scara/scenario/scenario.hpp"

namespace {

void print_summary(const scara::RunDescription& run, const scara::LoopResult& result,
                   const std::string& out_dir) {
  std::printf("scenario %s, controller %s, trajectory %d, disturbance %s, clock %s: %lld periods\n",
              run.scenario.c_str(), run.controller.c_str(), run.trajectory, run.disturbance ? "on" : "off",
              run.clock.c_str(), static_cast<long long>(result.periods));
  if (result.diverged) std::printf("  DIVERGED at t = %.3f s (plant state left its bounds)\n", result.diverged_at_s);
  std::printf("  joint      MAPE          IAE       IAE/T\n");
  const scara::JointVector mean = result.metrics.iae_mean();
  for (int j = 0; j < scara::kJointCount; ++j) {
    std::printf("  %d     %9.5f    %9.5f   %9.5f\n", j + 1, result.metrics.mape()(j), result.metrics.iae()(j),
                mean(j));
  }
  std::printf("  wrote %s/report.json and %s/trace.csv\n", out_dir.c_str(), out_dir.c_str());
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"SCARA closed loop, all cores in one process (no DDS)"};
  std::string scenario_name = "default";
  std::string scenario_dir = "deploy/scenarios";
  std::string controller_kind = "fadsc";
  int trajectory = 1;
  double duration_s = 0.0;
  std::string out_dir = "runs/inproc";
  std::string disturbance = "on";
  bool quiet = false;
  std::vector<std::string> overrides;
  app.add_option("--scenario", scenario_name, "scenario name (in --scenario-dir) or path to a .yaml");
  app.add_option("--scenario-dir", scenario_dir, "folder of scenario files");
  app.add_option("--controller", controller_kind, "dsc or fadsc")->check(CLI::IsMember({"dsc", "fadsc"}));
  app.add_option("--trajectory", trajectory, "1 = mixed sine, 2 = triangle")->check(CLI::IsMember({1, 2}));
  app.add_option("--duration", duration_s, "simulated seconds (default: the scenario's)")
      ->check(CLI::PositiveNumber);
  app.add_option("--out", out_dir, "output folder for report.json and trace.csv");
  app.add_option("--disturbance", disturbance, "on: friction and model uncertainty as in the scenario; off: none")
      ->check(CLI::IsMember({"on", "off"}));
  app.add_flag("--quiet", quiet, "print nothing on success");
  app.add_option("--set", overrides, "override a scenario value: dotted.key=value (repeatable)");
  CLI11_PARSE(app, argc, argv);

  try {
    scara::Scenario scenario = scara::load_scenario_file(scara::resolve_scenario_path(scenario_name, scenario_dir),
                                                         scara::parse_overrides(overrides));
    if (disturbance == "off") scara::disable_disturbance(scenario);
    if (duration_s <= 0.0) duration_s = scenario.duration_s;

    std::filesystem::create_directories(out_dir);
    scara::ScaraPlant plant(scenario.plant);
    auto controller = scara::make_controller(controller_kind, scenario);
    const scara::TrajectoryGenerator reference = scara::make_trajectory(trajectory, scenario);
    scara::TraceWriter trace(out_dir + "/trace.csv");

    const auto periods = scara::period_count(duration_s, scenario.control_period_s);
    const scara::LoopResult result = scara::run_closed_loop(
        plant, *controller, reference, scenario.initial_state, scenario.control_period_s, periods,
        [&](const scara::LoopSample& s) { trace.write(s.time_s, s.state->position, s.reference->position, *s.torque); });
    trace.flush();

    const scara::RunDescription run{scenario.name, controller_kind, trajectory, "inproc", disturbance == "on"};
    nlohmann::json report = scara::make_report(run, result.metrics, result.periods);
    report["diverged"] = result.diverged;
    if (result.diverged) report["diverged_at_s"] = result.diverged_at_s;
    report["adaptive_weight_norm"] = controller->adaptive_weight_norm();
    report["plant_solver_fallbacks"] = plant.fallback_steps();
    scara::write_report(out_dir + "/report.json", report);
    if (!quiet) print_summary(run, result, out_dir);
    return result.diverged ? 3 : 0;
  } catch (const std::exception& error) {
    spdlog::error("{}", error.what());
    return 2;
  }
}

#pragma once
// Helpers shared by the core tests: the shipped scenarios and a closed-loop run.

#include <string>

#include "scara/inproc/closed_loop.hpp"
#include "scara/scenario/factory.hpp"
#include "scara/scenario/scenario.hpp"

namespace scara::test {

inline std::string scenario_path(const std::string& name) {
  return std::string(SCARA_SOURCE_DIR) + "/deploy/scenarios/" + name + ".yaml";
}

inline Scenario shipped_scenario(const std::string& name) { return load_scenario_file(scenario_path(name)); }

inline LoopResult run_scenario(const Scenario& scenario, const std::string& controller_kind, int trajectory,
                               double duration_s = -1.0) {
  ScaraPlant plant(scenario.plant);
  auto controller = make_controller(controller_kind, scenario);
  const TrajectoryGenerator reference = make_trajectory(trajectory, scenario);
  const double duration = duration_s > 0.0 ? duration_s : scenario.duration_s;
  return run_closed_loop(plant, *controller, reference, scenario,
                         period_count(duration, scenario.control_period_s));
}

}  // namespace scara::test

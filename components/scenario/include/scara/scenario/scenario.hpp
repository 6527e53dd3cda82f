#pragma once
// A scenario: every number of a run, read from a YAML file under deploy/scenarios/.
// The file format is documented in docs/scenarios.md; every key is required to be known, typed
// and in range, and a violation stops the run with ScenarioError naming file, key and rule.

#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "scara/common/types.hpp"
#include "scara/controller/control_laws.hpp"
#include "scara/loop/command_loss.hpp"
#include "scara/model/scara_model.hpp"
#include "scara/plant/plant.hpp"
#include "scara/trajgen/trajectory.hpp"

namespace scara {

class ScenarioError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// The loop's decisions (docs/loop-decisions.md): the same in every mode, so they belong to the
/// scenario, not to the deployment.
struct LoopParameters {
  loop::CommandLossParameters command_loss;     ///< loop.command_loss.{hold_periods, ramp_periods}
  std::uint64_t failover_after_periods = 5;     ///< a standby that served this many periods in a row takes over
  std::uint64_t standby_eligible_after = 200;   ///< answers before a standby may serve (settled filters)
  double command_torque_bound = 1.0e4;          ///< |τ_j| above this is rejected as out of range, not saturated
  std::int64_t swap_blend_periods = 0;          ///< loop.swap.blend_periods: a swap blends old → new over B periods (arbiter.hpp)
};

struct Scenario {
  std::string name;
  std::string source_path;
  std::string description;
  double control_period_s = 0.001;
  double duration_s = 10.0;
  JointState initial_state;
  PlantParameters plant;       // plant.model is also DSC's and CTC's nominal model
  ControlLawParameters controllers;  // one entry per registered law (scara/controller/control_laws.hpp)
  TrajectoryParameters trajectories;
  LoopParameters loop;
};

// A command-line override "dotted.key=value", the value read as YAML (e.g. "controllers.fadsc.k=15",
// "model.drive_inertia=[0, 0, 0, 0]"). The key must already exist in the file.
struct ScenarioOverride {
  std::string key;
  std::string value;
};
// Parses "key=value"; throws ScenarioError naming the text if there is no '='.
ScenarioOverride parse_override(const std::string& text);
// Every "--set" value of a command line, parsed; throws ScenarioError at the first bad one.
std::vector<ScenarioOverride> parse_overrides(const std::vector<std::string>& texts);

// Reads and validates a scenario file, after applying the overrides. Throws ScenarioError.
Scenario load_scenario_file(const std::string& path, const std::vector<ScenarioOverride>& overrides = {});
// NAME → DIR/NAME.yaml; a value containing '/' or ending in .yaml is taken as a path.
std::string resolve_scenario_path(const std::string& name_or_path, const std::string& scenario_directory);

// Turns the friction and the model uncertainty off (the paper's "without disturbance").
void disable_disturbance(Scenario& scenario);

}  // namespace scara

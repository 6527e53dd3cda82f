#pragma once
// Inputs shared by the Google Benchmark suite (controller_bench.cpp) and the instruction-count
// driver (instruction_driver.cpp), so that both measure the same work on the same data.
//
// Controller and plant benchmarks replay samples recorded from a real closed-loop run of the
// default scenario (FADSC, trajectory 1, 10 s), every 10th period: 1000 (state, reference,
// torque) samples that cover the whole run, so exp() and the friction solver see the values
// they see in the loop rather than one fixed point.

#include <cstddef>
#include <stdexcept>
#include <string>
#include <vector>

#include "scara/common/types.hpp"
#include "scara/controller/fadsc_controller.hpp"
#include "scara/inproc/closed_loop.hpp"
#include "scara/scenario/factory.hpp"
#include "scara/scenario/scenario.hpp"

#ifndef SCARA_SOURCE_DIR
#error "SCARA_SOURCE_DIR must be defined (bench/CMakeLists.txt does)"
#endif

namespace scara::bench {

inline const std::string& default_scenario_path() {
  static const std::string path = std::string(SCARA_SOURCE_DIR) + "/deploy/scenarios/default.yaml";
  return path;
}

inline const Scenario& default_scenario() {
  static const Scenario scenario = load_scenario_file(default_scenario_path());
  return scenario;
}

struct Sample {
  JointState state;
  JointReference reference;
  JointVector torque = JointVector::Zero();
};

// 1000 samples of the default scenario's FADSC run on trajectory 1 (every 10th of 10 000 periods).
inline const std::vector<Sample>& recorded_samples() {
  static const std::vector<Sample> samples = [] {
    const Scenario& scenario = default_scenario();
    ScaraPlant plant(scenario.plant);
    auto controller = make_controller("fadsc", scenario);
    const TrajectoryGenerator trajectory = make_trajectory(1, scenario);
    const auto periods = period_count(scenario.duration_s, scenario.control_period_s);
    std::vector<Sample> out;
    out.reserve(static_cast<std::size_t>(periods / 10 + 1));
    const LoopResult result =
        run_closed_loop(plant, *controller, trajectory, scenario, periods,
                        [&](const LoopSample& s) {
                          if (s.period % 10 == 0) out.push_back(Sample{*s.state, *s.reference, *s.torque});
                        });
    if (result.diverged) throw std::runtime_error("bench: the recording run diverged");
    return out;
  }();
  return samples;
}

// The default FADSC parameters with the first n of q1..q4, dq1..dq4 as fuzzy inputs (3^n rules).
inline FadscParameters fadsc_with_inputs(int n) {
  if (n < 1 || n > 2 * kJointCount) throw std::invalid_argument("bench: 1 to 8 fuzzy inputs");
  FadscParameters parameters = default_scenario().controllers.fadsc;
  parameters.inputs.clear();
  for (int i = 0; i < n; ++i) {
    const auto signal = i < kJointCount ? FuzzyInput::Signal::kPosition : FuzzyInput::Signal::kVelocity;
    parameters.inputs.push_back(FuzzyInput{signal, i % kJointCount});
  }
  return parameters;
}

// A state with every joint sliding: the torque holds gravity and the friction at this velocity,
// so no joint stops or reverses within the period.
struct PlantCase {
  JointState state;
  JointVector torque;
};

inline PlantCase sliding_case() {
  const Scenario& scenario = default_scenario();
  PlantCase c;
  c.state.position << 0.3, 0.5, 0.05, -0.2;
  c.state.velocity << 1.0, -0.8, 0.2, 0.9;
  c.torque = gravity_vector(scenario.plant.model) +
             stribeck_friction(scenario.plant.friction, c.state.velocity) +
             coriolis_matrix(scenario.plant.model, c.state.position, c.state.velocity) * c.state.velocity;
  return c;
}

// A state with every joint at rest and held by static friction: the torque cancels gravity and
// adds less than f_s on each joint.
inline PlantCase sticking_case() {
  const Scenario& scenario = default_scenario();
  PlantCase c;
  c.state.position << 0.3, 0.5, 0.05, -0.2;
  c.state.velocity.setZero();
  c.torque = gravity_vector(scenario.plant.model) + (JointVector() << 5.0, -5.0, 2.0, 20.0).finished();
  return c;
}

}  // namespace scara::bench

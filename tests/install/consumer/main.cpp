// scara_consumer PERIODS OUT.json: uses the installed cores as a third party would.
//  1. forward and inverse kinematics (scara::model) of a pose whose answer is known by hand;
//  2. a DSC controller (scara::controller_core) holding the arm at rest for a few periods: with
//     no tracking error, eq. 23 reduces to gravity compensation, τ = G = (0, 0, −(m3 + m4) g, 0);
//  3. the in-process closed loop (scara::scenario, scara::inproc_loop) of FADSC on trajectory 1
//     for PERIODS periods of the installed default scenario, its report written by scara::monitor_report to OUT.json,
//     which the test compares with the installed scara_inproc's report of the same run.
// Exit 0 when 1 and 2 hold, 1 when a check fails, 2 on bad arguments.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <numbers>
#include <string>

#include "scara/controller/dsc_controller.hpp"
#include "scara/inproc/closed_loop.hpp"
#include "scara/model/scara_model.hpp"
#include "scara/monitor/report.hpp"
#include "scara/plant/plant.hpp"
#include "scara/scenario/factory.hpp"
#include "scara/scenario/scenario.hpp"

namespace {

int failures = 0;

void expect_near(const char* what, double actual, double expected, double tolerance) {
  const bool ok = std::abs(actual - expected) <= tolerance;
  std::printf("%s %s: %.17g (expected %.17g)\n", ok ? "ok  " : "FAIL", what, actual, expected);
  if (!ok) ++failures;
}

void check_kinematics() {
  const scara::ScaraParameters arm;  // l1 = 0.20 m, l2 = 0.25 m, d1 = 0
  scara::JointVector q;
  q << std::numbers::pi / 2.0, -std::numbers::pi / 2.0, 0.1, 0.0;
  // Link 1 points along y (0, 0.20), link 2 back along x: the tool is at (0.25, 0.20), z = d1 − d3.
  const scara::ToolPose pose = scara::forward_kinematics(arm, q);
  expect_near("fk x", pose.x, 0.25, 1e-12);
  expect_near("fk y", pose.y, 0.20, 1e-12);
  expect_near("fk z", pose.z, -0.1, 1e-12);
  expect_near("fk yaw", pose.yaw, 0.0, 1e-12);
  const scara::JointVector back = scara::inverse_kinematics(arm, pose, scara::ElbowBranch::kNegative);
  for (int joint = 0; joint < scara::kJointCount; ++joint) {
    const std::string what = "ik q" + std::to_string(joint + 1);
    expect_near(what.c_str(), back(joint), q(joint), 1e-9);
  }
}

void check_dsc_holds_gravity() {
  scara::DscParameters parameters;  // c1 = 1, c2 = 50, u = 0.01, the paper's rigid body
  scara::DscController controller(parameters);
  controller.configure(0.001);
  scara::JointState state;
  state.position << 0.3, -0.4, 0.05, 0.2;
  scara::JointReference reference;
  reference.position = state.position;
  const double tool_weight = -(parameters.nominal_model.link3_mass + parameters.nominal_model.link4_mass) *
                             parameters.nominal_model.gravity;
  for (int period = 0; period < 5; ++period) {
    const double t = period * 0.001;
    state.time_s = reference.time_s = t;
    const scara::JointVector torque = controller.update(t, state, reference);
    const std::string prefix = "dsc period " + std::to_string(period) + " tau";
    expect_near((prefix + "1").c_str(), torque(0), 0.0, 1e-12);
    expect_near((prefix + "2").c_str(), torque(1), 0.0, 1e-12);
    expect_near((prefix + "3").c_str(), torque(2), tool_weight, 1e-12);
    expect_near((prefix + "4").c_str(), torque(3), 0.0, 1e-12);
  }
}

void run_fadsc_loop(const std::string& scenario_path, std::int64_t periods, const std::string& out) {
  const scara::Scenario scenario = scara::load_scenario_file(scenario_path);
  auto controller = scara::make_controller("fadsc", scenario);
  const scara::TrajectoryGenerator trajectory = scara::make_trajectory(1, scenario);
  scara::ScaraPlant plant(scenario.plant);
  const scara::LoopResult result = scara::run_closed_loop(plant, *controller, trajectory, scenario, periods);
  const scara::RunDescription run{scenario.name, "fadsc", 1, "inproc", true};
  scara::write_report(out, scara::make_report(run, result.metrics, result.effort, result.periods));
  std::printf("closed loop: scenario %s, %lld periods, MAPE joint 1 %.17g, diverged %d; wrote %s\n",
              scenario_path.c_str(), static_cast<long long>(result.periods), result.metrics.mape()(0),
              result.diverged ? 1 : 0, out.c_str());
  if (result.periods != periods || result.diverged) ++failures;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 3) {
    std::fprintf(stderr, "usage: scara_consumer PERIODS OUT.json\n");
    return 2;
  }
  char* end = nullptr;
  const long long periods = std::strtoll(argv[1], &end, 10);
  if (*argv[1] == '\0' || *end != '\0' || periods <= 0) {
    std::fprintf(stderr, "scara_consumer: PERIODS must be an integer > 0, got '%s'\n", argv[1]);
    return 2;
  }
  try {
    check_kinematics();
    check_dsc_holds_gravity();
    run_fadsc_loop(std::string(SCARA_SCENARIO_DIR) + "/default.yaml", periods, argv[2]);
  } catch (const std::exception& error) {
    std::fprintf(stderr, "scara_consumer: %s\n", error.what());
    return 1;
  }
  std::printf("%d checks failed\n", failures);
  return failures == 0 ? 0 : 1;
}

#include "scara/scenario/factory.hpp"

#include <stdexcept>

#include "scara/controller/control_laws.hpp"

namespace scara {

std::unique_ptr<TrackingController> make_controller(const std::string& kind, const Scenario& scenario) {
  std::unique_ptr<TrackingController> controller = control_law(kind).create(scenario.controllers);
  controller->configure(scenario.control_period_s);
  return controller;
}

TrajectoryGenerator make_trajectory(int trajectory, const Scenario& scenario) {
  if (trajectory != 1 && trajectory != 2) {
    throw std::invalid_argument("trajectory " + std::to_string(trajectory) +
                                " is unknown (known: 1 = mixed sine, 2 = triangle)");
  }
  return TrajectoryGenerator(static_cast<TrajectoryKind>(trajectory), scenario.trajectories);
}

loop::ArbiterParameters make_arbiter_parameters(const Scenario& scenario, std::vector<std::int32_t> controller_ids,
                                                std::int32_t initial_active) {
  loop::ArbiterParameters p;
  p.controller_ids = std::move(controller_ids);
  p.initial_active = initial_active;
  p.failover_after_periods = scenario.loop.failover_after_periods;
  p.standby_eligible_after = scenario.loop.standby_eligible_after;
  p.torque_bound = scenario.loop.command_torque_bound;
  p.swap_blend_periods = scenario.loop.swap_blend_periods;
  loop::validate(p);
  return p;
}

}  // namespace scara

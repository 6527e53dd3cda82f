#pragma once
// Builds the cores a scenario describes. One place, used by the in-process loop and every node.

#include <memory>
#include <cstdint>
#include <string>
#include <vector>

#include "scara/controller/tracking_controller.hpp"
#include "scara/loop/arbiter.hpp"
#include "scara/plant/plant.hpp"
#include "scara/scenario/scenario.hpp"
#include "scara/trajgen/trajectory.hpp"

namespace scara {

// kind: a registered control law (scara/controller/control_laws.hpp). Throws std::invalid_argument naming the kind otherwise. The returned
// controller is configured for the scenario's control period.
std::unique_ptr<TrackingController> make_controller(const std::string& kind, const Scenario& scenario);

// trajectory: 1 (mixed sine) or 2 (triangle). Throws std::invalid_argument otherwise.
TrajectoryGenerator make_trajectory(int trajectory, const Scenario& scenario);

/// The arbiter's parameters: the scenario's loop section (failover, eligibility, torque bound)
/// for these accepted controller ids, in standby priority order. Throws std::invalid_argument.
loop::ArbiterParameters make_arbiter_parameters(const Scenario& scenario, std::vector<std::int32_t> controller_ids,
                                                std::int32_t initial_active = -1);

}  // namespace scara

#pragma once
// The host side of a plugin law: a TrackingController that calls the plugin's C table
// (scara/controller/law_plugin_abi.h). Private to the controller core.

#include <memory>
#include <vector>

#include "scara/controller/control_laws.hpp"

namespace scara {

/// A new, unconfigured controller of the plugin law `law` (law.plugin != nullptr) from its scenario
/// section. Throws std::invalid_argument with the law's own message (which names the key and the
/// rule) when the plugin refuses the parameters.
std::unique_ptr<TrackingController> make_plugin_controller(const ControlLaw& law,
                                                           const std::vector<LawParameters::Entry>& section);

}  // namespace scara

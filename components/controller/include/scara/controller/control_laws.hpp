#pragma once
/// The control laws, registered by name in one place. Every list of laws in the project comes
/// from here: the nodes' --kind choices, the launcher's and deploy/swap's (through
/// `scara_inproc --list-control-laws`), the Cyclone controller, the scenario loader's
/// `controllers:` keys, the wire code of ControllerStatus.kind, deploy/tables. Adding a law is one
/// row in control_laws.cpp, its parameters in ControlLawParameters and the scenario's reader for
/// them (the loader refuses a registered law it cannot read).

#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "scara/controller/ctc_controller.hpp"
#include "scara/controller/dsc_controller.hpp"
#include "scara/controller/fadsc_controller.hpp"
#include "scara/controller/tracking_controller.hpp"

namespace scara {

/// Every law's parameters, as a scenario's `controllers:` section gives them.
struct ControlLawParameters {
  DscParameters dsc;
  FadscParameters fadsc;
  CtcParameters ctc;
};

struct ControlLaw {
  std::string_view name;      ///< as spelled on command lines, in scenarios and reports
  std::int32_t wire_kind;     ///< ControllerStatus.kind on the wire (0 is "unknown")
  std::string_view title;     ///< one line: what the law is, with the paper's equation
  /// A new, unconfigured controller of this law. Throws std::invalid_argument on bad parameters.
  std::unique_ptr<TrackingController> (*make)(const ControlLawParameters&);
};

/// Every registered law, in the order tables list them.
std::span<const ControlLaw> control_laws() noexcept;
/// The law called `name`, or nullptr.
const ControlLaw* find_control_law(std::string_view name) noexcept;
/// The law with this wire code, or nullptr.
const ControlLaw* find_control_law(std::int32_t wire_kind) noexcept;
/// Every name, in registry order.
std::vector<std::string> control_law_names();
/// "dsc, fadsc, ctc": for error messages.
std::string control_law_list(std::string_view separator = ", ");
/// The law called `name`; throws std::invalid_argument naming it and the known ones otherwise.
const ControlLaw& control_law(std::string_view name);

}  // namespace scara

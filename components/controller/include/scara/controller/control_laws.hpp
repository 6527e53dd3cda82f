#pragma once
/// The control laws, registered by name in one place. Every list of laws in the project comes
/// from here: the nodes' --kind choices, the launcher's and deploy/swap's (through
/// `scara_inproc --list-control-laws`), the Cyclone controller, the scenario loader's
/// `controllers:` keys, the wire code of ControllerStatus.kind, deploy/tables. Adding a law is one
/// row in control_laws.cpp, its parameters in ControlLawParameters and the scenario's reader for
/// them (the loader refuses a registered law it cannot read). A law can also come from a plugin
/// (scara/controller/law_plugin.hpp, docs/control-laws.md): load_law_plugins() adds it to the same
/// registry before anything reads it, so every one of those lists names it too.

#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "scara/controller/ctc_controller.hpp"
#include "scara/controller/dsc_controller.hpp"
#include "scara/controller/fadsc_controller.hpp"
#include "scara/controller/law_plugin.hpp"
#include "scara/controller/tracking_controller.hpp"

namespace scara {

/// Every law's parameters, as a scenario's `controllers:` section gives them.
struct ControlLawParameters {
  DscParameters dsc;
  FadscParameters fadsc;
  CtcParameters ctc;
  /// A plugin law's `controllers.<name>` section, by law name (absent: no section, no keys).
  std::map<std::string, std::vector<LawParameters::Entry>, std::less<>> plugins;
};

struct ControlLaw {
  std::string_view name;      ///< as spelled on command lines, in scenarios and reports
  std::int32_t wire_kind;     ///< ControllerStatus.kind on the wire (0 is "unknown")
  std::string_view title;     ///< one line: what the law is, with the paper's equation
  /// A built-in law's constructor; nullptr for a plugin law (use create()).
  std::unique_ptr<TrackingController> (*make)(const ControlLawParameters&) = nullptr;
  const scara_law_plugin* plugin = nullptr;  ///< a plugin law's C table, else nullptr
  std::string_view plugin_file;              ///< the file it was loaded from, else empty

  /// A new, unconfigured controller of this law. Throws std::invalid_argument on bad parameters
  /// (a plugin law's message names `controllers.<name>.<key>` and the rule).
  std::unique_ptr<TrackingController> create(const ControlLawParameters& parameters) const;
};

/// The environment variable that carries plugin files from a launcher to every process it
/// starts: absolute paths separated by ':' (docs/control-laws.md "Loading").
inline constexpr const char* kLawPluginsVariable = "SCARA_LAW_PLUGINS";

/// Loads each plugin file in SCARA_LAW_PLUGINS and then in `files`, once each, into the registry,
/// and puts them all in SCARA_LAW_PLUGINS so that processes started from here load the same. Call
/// it before anything reads the registry (every main does, first). Throws std::runtime_error
/// naming the file and what is wrong: it cannot be opened, it has no entry point, its interface
/// version is not this build's, its table is incomplete, its name is malformed or already taken.
void load_law_plugins(const std::vector<std::string>& files = {});
/// The values of every `--law-plugin FILE` / `--law-plugin=FILE` in argv (for the mains, which must
/// load plugins before they build the --kind choices from the registry).
std::vector<std::string> law_plugin_arguments(int argc, const char* const* argv);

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

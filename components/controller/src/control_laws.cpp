#include "scara/controller/control_laws.hpp"

#include <array>
#include <stdexcept>

namespace scara {
namespace {

template <typename Controller, auto Member>
std::unique_ptr<TrackingController> make(const ControlLawParameters& parameters) {
  return std::make_unique<Controller>(parameters.*Member);
}

// Wire codes are part of the IDL contract (ControllerStatus.kind): never renumber a law.
const std::array<ControlLaw, 3> kLaws{{
    {"dsc", 1, "model-based dynamic surface control (eq. 23)", &make<DscController, &ControlLawParameters::dsc>},
    {"fadsc", 2, "model-free fuzzy adaptive dynamic surface control (eqs. 29-36)",
     &make<FadscController, &ControlLawParameters::fadsc>},
    {"ctc", 3, "computed-torque control: nominal M, C, G with PD on the tracking error",
     &make<CtcController, &ControlLawParameters::ctc>},
}};

}  // namespace

std::span<const ControlLaw> control_laws() noexcept { return kLaws; }

const ControlLaw* find_control_law(std::string_view name) noexcept {
  for (const ControlLaw& law : kLaws) {
    if (law.name == name) return &law;
  }
  return nullptr;
}

const ControlLaw* find_control_law(std::int32_t wire_kind) noexcept {
  for (const ControlLaw& law : kLaws) {
    if (law.wire_kind == wire_kind) return &law;
  }
  return nullptr;
}

std::vector<std::string> control_law_names() {
  std::vector<std::string> names;
  for (const ControlLaw& law : kLaws) names.emplace_back(law.name);
  return names;
}

std::string control_law_list(std::string_view separator) {
  std::string list;
  for (const ControlLaw& law : kLaws) {
    if (!list.empty()) list += separator;
    list += law.name;
  }
  return list;
}

const ControlLaw& control_law(std::string_view name) {
  if (const ControlLaw* law = find_control_law(name)) return *law;
  throw std::invalid_argument("controller kind '" + std::string(name) + "' is unknown (known: " +
                              control_law_list() + ")");
}

}  // namespace scara

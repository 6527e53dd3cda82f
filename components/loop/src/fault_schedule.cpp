#include "scara/loop/fault_schedule.hpp"

#include <algorithm>
#include <cctype>
#include <stdexcept>

namespace scara::loop {

namespace {

[[noreturn]] void bad(const std::string& spec, const std::string& rule) {
  throw std::invalid_argument("--fault '" + spec + "': " + rule +
                              " (forms: silent:ID@P+N, nan:ID@P+N, late:ID@P+N, drop-state@P+N, drop-reference@P+N, "
                              "lose-state:ID@P+N)");
}

std::int64_t whole_number(const std::string& spec, const std::string& text, const char* what, std::int64_t minimum) {
  if (text.empty() || text.size() > 12) bad(spec, std::string(what) + " must be a whole number");
  for (const char c : text) {
    if (!std::isdigit(static_cast<unsigned char>(c))) bad(spec, std::string(what) + " must be a whole number");
  }
  const std::int64_t value = std::stoll(text);
  if (value < minimum) bad(spec, std::string(what) + " must be >= " + std::to_string(minimum));
  return value;
}

}  // namespace

void FaultSchedule::check_controllers(const std::vector<std::int32_t>& ids) const {
  for (const Fault& fault : faults_) {
    if (fault.controller_id < 0) continue;  // the drops concern every controller
    if (std::find(ids.begin(), ids.end(), fault.controller_id) != ids.end()) continue;
    std::string known;
    for (const std::int32_t id : ids) known += (known.empty() ? "" : ", ") + std::to_string(id);
    throw std::invalid_argument("--fault '" + to_string(fault) + "': there is no controller id " +
                                std::to_string(fault.controller_id) + " in this run (ids: " + known + ")");
  }
}

Fault parse_fault(const std::string& spec) {
  Fault fault;
  const auto at = spec.find('@');
  if (at == std::string::npos) bad(spec, "no '@P+N' period window");
  std::string head = spec.substr(0, at);
  const std::string window = spec.substr(at + 1);
  const auto plus = window.find('+');
  if (plus == std::string::npos) bad(spec, "the window must be P+N (first period, number of periods)");
  fault.first_period = whole_number(spec, window.substr(0, plus), "P", 0);
  fault.periods = whole_number(spec, window.substr(plus + 1), "N", 1);
  const auto colon = head.find(':');
  const std::string kind = head.substr(0, colon);
  if (kind == "silent" || kind == "nan" || kind == "late" || kind == "lose-state") {
    if (colon == std::string::npos) bad(spec, "'" + kind + "' needs a controller id, as " + kind + ":ID@P+N");
    fault.kind = kind == "silent"       ? FaultKind::kSilent
                 : kind == "nan"        ? FaultKind::kNonFinite
                 : kind == "late"       ? FaultKind::kLate
                                        : FaultKind::kLoseState;
    fault.controller_id = static_cast<std::int32_t>(whole_number(spec, head.substr(colon + 1), "ID", 0));
  } else if (kind == "drop-state" || kind == "drop-reference") {
    if (colon != std::string::npos) bad(spec, "'" + kind + "' takes no controller id");
    fault.kind = kind == "drop-state" ? FaultKind::kDropState : FaultKind::kDropReference;
  } else {
    bad(spec, "unknown fault kind '" + kind + "'");
  }
  return fault;
}

std::string to_string(const Fault& fault) {
  const std::string window = "@" + std::to_string(fault.first_period) + "+" + std::to_string(fault.periods);
  switch (fault.kind) {
    case FaultKind::kSilent: return "silent:" + std::to_string(fault.controller_id) + window;
    case FaultKind::kNonFinite: return "nan:" + std::to_string(fault.controller_id) + window;
    case FaultKind::kLate: return "late:" + std::to_string(fault.controller_id) + window;
    case FaultKind::kDropState: return "drop-state" + window;
    case FaultKind::kDropReference: return "drop-reference" + window;
    case FaultKind::kLoseState: return "lose-state:" + std::to_string(fault.controller_id) + window;
  }
  return "?";
}

FaultSchedule FaultSchedule::parse(const std::vector<std::string>& specs) {
  std::vector<Fault> faults;
  faults.reserve(specs.size());
  for (const std::string& spec : specs) faults.push_back(parse_fault(spec));
  return FaultSchedule(std::move(faults));
}

std::vector<std::string> FaultSchedule::specs() const {
  std::vector<std::string> out;
  for (const Fault& fault : faults_) out.push_back(to_string(fault));
  return out;
}

bool FaultSchedule::any(FaultKind kind, std::int32_t controller_id, std::int64_t period) const noexcept {
  for (const Fault& fault : faults_) {
    if (fault.kind != kind || !fault.covers(period)) continue;
    if (controller_id < 0 || fault.controller_id == controller_id) return true;
  }
  return false;
}

bool FaultSchedule::silent(std::int32_t id, std::int64_t period) const noexcept {
  return any(FaultKind::kSilent, id, period);
}
bool FaultSchedule::non_finite(std::int32_t id, std::int64_t period) const noexcept {
  return any(FaultKind::kNonFinite, id, period);
}
bool FaultSchedule::late(std::int32_t id, std::int64_t period) const noexcept {
  return any(FaultKind::kLate, id, period);
}
bool FaultSchedule::state_dropped(std::int64_t period) const noexcept {
  return any(FaultKind::kDropState, -1, period);
}
bool FaultSchedule::reference_dropped(std::int64_t period) const noexcept {
  return any(FaultKind::kDropReference, -1, period);
}
bool FaultSchedule::state_lost(std::int32_t id, std::int64_t period) const noexcept {
  return any(FaultKind::kLoseState, id, period);
}
const Fault* FaultSchedule::link_fault() const noexcept {
  for (const Fault& fault : faults_) {
    if (fault.kind == FaultKind::kLoseState) return &fault;
  }
  return nullptr;
}
bool FaultSchedule::runs(std::int32_t id, std::int64_t period) const noexcept {
  return !silent(id, period) && !state_dropped(period) && !reference_dropped(period);
}
bool FaultSchedule::sends_answer(std::int32_t id, std::int64_t period) const noexcept {
  return runs(id, period) && !late(id, period);
}
bool FaultSchedule::delivers_valid_answer(std::int32_t id, std::int64_t period) const noexcept {
  return runs(id, period) && !non_finite(id, period) && !late(id, period);
}

}  // namespace scara::loop

#include "scara/scenario/scenario.hpp"

#include <cmath>
#include <functional>
#include <map>
#include <set>
#include <sstream>
#include <vector>

#include <yaml-cpp/yaml.h>

namespace scara {
namespace {

// Walks a YAML tree, remembering the file and the dotted key path for error messages.
class Reader {
 public:
  Reader(std::string file, YAML::Node node, std::string path = "")
      : file_(std::move(file)), node_(std::move(node)), path_(std::move(path)) {}

  [[noreturn]] void fail(const std::string& key, const std::string& rule) const {
    std::ostringstream message;
    message << file_ << ": key '" << join(key) << "': " << rule;
    throw ScenarioError(message.str());
  }

  // Requires a mapping whose keys are all in `allowed`.
  void expect_keys(std::initializer_list<const char*> allowed) const {
    expect_keys(std::set<std::string>(allowed.begin(), allowed.end()));
  }
  void expect_keys(const std::set<std::string>& names) const {
    if (!node_.IsMap()) fail("", "must be a mapping");
    for (const auto& entry : node_) {
      const std::string key = entry.first.as<std::string>();
      if (names.count(key) == 0) {
        std::string list;
        for (const auto& name : names) list += (list.empty() ? "" : ", ") + name;
        fail(key, "unknown key (known here: " + list + ")");
      }
    }
  }

  bool has(const std::string& key) const { return node_[key].IsDefined() && !node_[key].IsNull(); }

  Reader child(const std::string& key) const {
    if (!has(key)) fail(key, "is required");
    return Reader(file_, node_[key], join(key));
  }

  double number(const std::string& key, const std::function<bool(double)>& rule,
                const std::string& rule_text) const {
    if (!has(key)) fail(key, "is required (" + rule_text + ")");
    const double value = as_number(node_[key], key);
    if (!rule(value)) fail(key, rule_text + ", got " + text(node_[key]));
    return value;
  }

  double number_or(const std::string& key, double fallback, const std::function<bool(double)>& rule,
                   const std::string& rule_text) const {
    return has(key) ? number(key, rule, rule_text) : fallback;
  }

  bool boolean(const std::string& key) const {
    if (!has(key)) fail(key, "is required (true or false)");
    try {
      return node_[key].as<bool>();
    } catch (const YAML::Exception&) {
      fail(key, "must be true or false, got '" + text(node_[key]) + "'");
    }
  }

  int integer(const std::string& key, int low, int high) const {
    if (!has(key)) fail(key, "is required");
    const double value = as_number(node_[key], key);
    if (value != std::floor(value) || value < low || value > high) {
      fail(key, "must be an integer in [" + std::to_string(low) + ", " + std::to_string(high) +
                    "], got " + text(node_[key]));
    }
    return static_cast<int>(value);
  }

  std::string string(const std::string& key) const {
    if (!has(key)) fail(key, "is required");
    if (!node_[key].IsScalar()) fail(key, "must be a string");
    return node_[key].as<std::string>();
  }

  std::vector<double> numbers(const std::string& key, std::size_t min_count, std::size_t max_count,
                              const std::function<bool(double)>& rule, const std::string& rule_text) const {
    if (!has(key)) fail(key, "is required (a list of numbers)");
    const YAML::Node list = node_[key];
    if (!list.IsSequence() || list.size() < min_count || list.size() > max_count) {
      fail(key, min_count == max_count ? "must be a list of " + std::to_string(min_count) + " numbers"
                                       : "must be a list of " + std::to_string(min_count) + " to " +
                                             std::to_string(max_count) + " numbers");
    }
    std::vector<double> values;
    for (std::size_t i = 0; i < list.size(); ++i) {
      const std::string item = key + "[" + std::to_string(i) + "]";
      const double value = as_number(list[i], item);
      if (!rule(value)) fail(item, rule_text + ", got " + text(list[i]));
      values.push_back(value);
    }
    return values;
  }

  JointVector joints(const std::string& key, const std::function<bool(double)>& rule,
                     const std::string& rule_text) const {
    const std::vector<double> values = numbers(key, kJointCount, kJointCount, rule, rule_text);
    return Eigen::Map<const JointVector>(values.data());
  }

  std::vector<std::string> strings(const std::string& key) const {
    if (!has(key) || !node_[key].IsSequence()) fail(key, "must be a list of names");
    std::vector<std::string> values;
    std::size_t i = 0;
    for (const auto& item : node_[key]) {
      // A map or list item would otherwise escape as yaml-cpp's anonymous "bad conversion".
      if (!item.IsScalar()) fail(key + "[" + std::to_string(i) + "]", "must be a name");
      values.push_back(item.as<std::string>());
      ++i;
    }
    return values;
  }

  // A plugin law's section (docs/control-laws.md "Parameters"): every key with its number or list
  // of numbers, in file order. The law itself says which keys it takes and what they must be.
  std::vector<LawParameters::Entry> law_parameters() const {
    if (!node_.IsMap()) fail("", "must be a mapping of parameter names to numbers or lists of numbers");
    std::vector<LawParameters::Entry> entries;
    for (const auto& entry : node_) {
      const std::string key = entry.first.as<std::string>();
      if (entry.second.IsSequence()) {
        entries.push_back({key, numbers(key, 1, 1024, [](double) { return true; }, "")});
      } else {
        entries.push_back({key, {as_number(entry.second, key)}});
      }
    }
    return entries;
  }

  // The message of a check made outside the loader (a plugin law's own), after the file's name.
  [[noreturn]] void fail_with(const std::string& message) const { throw ScenarioError(file_ + ": " + message); }

 private:
  std::string join(const std::string& key) const {
    if (key.empty()) return path_;
    return path_.empty() ? key : path_ + "." + key;
  }
  static std::string text(const YAML::Node& node) {
    if (node.IsScalar()) return node.Scalar();
    std::ostringstream out;
    out << node;
    return out.str();
  }
  double as_number(const YAML::Node& node, const std::string& key) const {
    if (!node.IsScalar()) fail(key, "must be a number");
    try {
      const double value = node.as<double>();
      if (std::isnan(value)) fail(key, "must be a number, got NaN");
      return value;
    } catch (const YAML::Exception&) {
      fail(key, "must be a number, got '" + node.Scalar() + "'");
    }
  }

  std::string file_;
  YAML::Node node_;
  std::string path_;
};

const auto kPositive = [](double v) { return std::isfinite(v) && v > 0.0; };
const auto kNonNegative = [](double v) { return std::isfinite(v) && v >= 0.0; };
const auto kFinite = [](double v) { return std::isfinite(v); };

void read_model(const Reader& r, ScaraParameters& m) {
  r.expect_keys({"link_mass", "link1_length", "link2_length", "tool_radius", "base_height", "gravity",
                 "drive_inertia"});
  const JointVector mass = r.joints("link_mass", kPositive, "every link mass must be finite and > 0 [kg]");
  m.link1_mass = mass(0);
  m.link2_mass = mass(1);
  m.link3_mass = mass(2);
  m.link4_mass = mass(3);
  m.link1_length = r.number("link1_length", kPositive, "must be finite and > 0 [m]");
  m.link2_length = r.number("link2_length", kPositive, "must be finite and > 0 [m]");
  m.tool_radius = r.number("tool_radius", kNonNegative, "must be finite and >= 0 [m]");
  m.base_height = r.number_or("base_height", 0.0, kFinite, "must be finite [m]");
  m.gravity = r.number("gravity", kNonNegative, "must be finite and >= 0 [m/s^2]");
  m.drive_inertia = r.joints("drive_inertia", kNonNegative, "must be finite and >= 0 [kg m^2]");
}

void read_plant(const Reader& r, PlantParameters& p) {
  r.expect_keys({"substeps", "torque_limit", "torque_rate_limit", "stroke_limits", "divergence_velocity",
                 "link_mass_scale", "friction", "uncertainty"});
  p.substeps = r.integer("substeps", 1, 100000);
  // The arm's link masses against the nominal model's (model.link_mass, which DSC and CTC keep):
  // a robustness study draws them (deploy/sweep --draws). Optional; 1 = the model's mass.
  if (r.has("link_mass_scale")) {
    const JointVector scale = r.joints("link_mass_scale", kPositive, "every mass scale must be finite and > 0");
    p.model.link1_mass *= scale(0);
    p.model.link2_mass *= scale(1);
    p.model.link3_mass *= scale(2);
    p.model.link4_mass *= scale(3);
  }
  p.torque_limit = r.joints("torque_limit", [](double v) { return v > 0.0; },
                            "every torque limit must be > 0 (.inf for none)");
  // Optional, default off: the drive's slew limit per period (docs/plant.md "Drive slew limit").
  if (r.has("torque_rate_limit")) {
    p.torque_rate_limit = r.joints("torque_rate_limit", [](double v) { return v > 0.0; },
                                   "every torque rate limit must be > 0 [N m per period] (.inf for none)");
  }
  const std::vector<double> stroke = r.numbers("stroke_limits", 2, 2, [](double v) { return !std::isnan(v); },
                                               "must be numbers (-.inf/.inf for none)");
  if (!(stroke[0] < stroke[1])) r.fail("stroke_limits", "must satisfy min < max");
  p.stroke_min = stroke[0];
  p.stroke_max = stroke[1];
  p.divergence_velocity = r.number("divergence_velocity", kPositive, "must be finite and > 0");

  const Reader f = r.child("friction");
  f.expect_keys({"enabled", "coulomb", "static", "viscous", "stribeck_velocity"});
  p.friction.enabled = f.boolean("enabled");
  p.friction.coulomb = f.joints("coulomb", kNonNegative, "must be finite and >= 0");
  p.friction.static_ = f.joints("static", kNonNegative, "must be finite and >= 0");
  p.friction.viscous = f.joints("viscous", kNonNegative, "must be finite and >= 0");
  p.friction.stribeck_velocity = f.joints("stribeck_velocity", kPositive, "must be finite and > 0");

  const Reader u = r.child("uncertainty");
  u.expect_keys({"enabled", "inertia_fraction", "coriolis_fraction", "gravity_fraction", "angular_frequency"});
  p.uncertainty.enabled = u.boolean("enabled");
  p.uncertainty.inertia_fraction = u.number("inertia_fraction", [](double v) { return std::abs(v) < 1.0; },
                                            "must satisfy |value| < 1 so that the plant's M stays positive definite");
  p.uncertainty.coriolis_fraction = u.number("coriolis_fraction", kFinite, "must be finite");
  p.uncertainty.gravity_fraction = u.number("gravity_fraction", kFinite, "must be finite");
  p.uncertainty.angular_frequency = u.number("angular_frequency", kFinite, "must be finite [rad/s]");
}

const auto kFilterRule = [](double v) { return std::isfinite(v) && v > 0.0 && v < 2.0 / 3.0; };
const char* const kFilterText = "must satisfy 0 < u < 2/3 (the paper's stability condition after eq. 28)";

// Optional: the time constant T_b of the tracking bias (docs/controllers.md "Tracking mode").
const char* const kTrackingText = "must be finite and > 0 [s] (the tracking bias's time constant)";

void read_dsc(const Reader& d, Scenario& s) {
  d.expect_keys({"c1", "c2", "u", "tracking_time_constant"});
  s.controllers.dsc.first_surface_gain = d.number("c1", kPositive, "must be finite and > 0");
  s.controllers.dsc.second_surface_gain = d.number("c2", kPositive, "must be finite and > 0");
  s.controllers.dsc.filter_time_constant = d.number("u", kFilterRule, kFilterText);
  s.controllers.dsc.tracking_time_constant = d.number_or("tracking_time_constant", 0.2, kPositive, kTrackingText);
}

void read_fadsc(const Reader& f, Scenario& s) {
  f.expect_keys({"c1", "c2", "u", "m", "k", "inputs", "sets", "tracking_time_constant"});
  s.controllers.fadsc.first_surface_gain = f.number("c1", kPositive, "must be finite and > 0");
  s.controllers.fadsc.second_surface_gain = f.number("c2", kPositive, "must be finite and > 0");
  s.controllers.fadsc.filter_time_constant = f.number("u", kFilterRule, kFilterText);
  s.controllers.fadsc.adaptation_gain = f.number("m", kPositive, "the adaptation gain must be finite and > 0");
  s.controllers.fadsc.leakage = f.number("k", kNonNegative, "the leakage of eq. 36 must be finite and >= 0");
  s.controllers.fadsc.tracking_time_constant = f.number_or("tracking_time_constant", 0.5, kPositive, kTrackingText);
  if (2.0 * s.controllers.fadsc.leakage * s.control_period_s >= 2.0) {
    f.fail("k", "must satisfy 2 k T < 2 with T = control_period_s, or the discretised eq. 36 diverges");
  }
  s.controllers.fadsc.inputs.clear();
  const std::vector<std::string> inputs = f.strings("inputs");
  if (inputs.empty() || inputs.size() > 12) f.fail("inputs", "must list 1 to 12 signals");
  for (std::size_t i = 0; i < inputs.size(); ++i) {
    const auto parsed = parse_fuzzy_input(inputs[i]);
    if (!parsed) {
      f.fail("inputs[" + std::to_string(i) + "]",
             "unknown signal '" + inputs[i] + "' (known: q1..q4, dq1..dq4, qd1..qd4, dqd1..dqd4, e1..e4)");
    }
    s.controllers.fadsc.inputs.push_back(*parsed);
  }
  const Reader sets = f.child("sets");
  sets.expect_keys({"centres", "width"});
  s.controllers.fadsc.sets.centres = sets.numbers("centres", 1, 9, kFinite, "must be finite");
  s.controllers.fadsc.sets.width = sets.number("width", kPositive, "must be finite and > 0");
}

void read_ctc(const Reader& c, Scenario& s) {
  c.expect_keys({"kp", "kd", "tracking_time_constant"});
  s.controllers.ctc.proportional_gain = c.joints("kp", kPositive, "must be finite and > 0 [1/s^2]");
  s.controllers.ctc.derivative_gain = c.joints("kd", kPositive, "must be finite and > 0 [1/s]");
  s.controllers.ctc.tracking_time_constant = c.number_or("tracking_time_constant", 0.2, kPositive, kTrackingText);
}

// One reader per registered control law (scara/controller/control_laws.hpp): the `controllers:`
// keys are the registry's names, and a law registered without a reader here is refused.
struct LawReader {
  const char* name;
  void (*read)(const Reader&, Scenario&);
};
constexpr LawReader kLawReaders[] = {{"dsc", &read_dsc}, {"fadsc", &read_fadsc}, {"ctc", &read_ctc}};

void read_controllers(const Reader& r, Scenario& s) {
  std::set<std::string> names;
  for (const ControlLaw& law : control_laws()) names.emplace(law.name);
  r.expect_keys(names);
  for (const ControlLaw& law : control_laws()) {
    const LawReader* reader = nullptr;
    for (const LawReader& candidate : kLawReaders) {
      if (law.name == candidate.name) reader = &candidate;
    }
    if (law.plugin != nullptr) {
      // A plugin law's section is optional (the shipped scenarios predate it); the law validates
      // it now, so a bad key is refused when the scenario loads, before anything starts.
      if (r.has(std::string(law.name))) {
        s.controllers.plugins[std::string(law.name)] = r.child(std::string(law.name)).law_parameters();
      }
      try {
        (void)law.create(s.controllers);
      } catch (const std::invalid_argument& error) {
        r.fail_with(error.what());
      }
      continue;
    }
    if (reader == nullptr) r.fail(std::string(law.name), "is a registered control law the scenario loader cannot read");
    reader->read(r.child(std::string(law.name)), s);
  }
}

void read_trajectories(const Reader& r, TrajectoryParameters& t) {
  r.expect_keys({"mixed_sine", "triangle"});
  const Reader sine = r.child("mixed_sine");
  sine.expect_keys({"amplitudes", "angular_frequencies"});
  const auto amplitudes = sine.numbers("amplitudes", 1, 16, kFinite, "must be finite");
  const auto frequencies = sine.numbers("angular_frequencies", 1, 16, kFinite, "must be finite [rad/s]");
  if (amplitudes.size() != frequencies.size()) {
    sine.fail("angular_frequencies", "must have as many entries as amplitudes");
  }
  t.mixed_sine.components.clear();
  for (std::size_t i = 0; i < amplitudes.size(); ++i) t.mixed_sine.components.push_back({amplitudes[i], frequencies[i]});
  const Reader triangle = r.child("triangle");
  triangle.expect_keys({"slopes", "period_s"});
  t.triangle.slope = triangle.joints("slopes", kFinite, "must be finite");
  t.triangle.period_s = triangle.number("period_s", kPositive, "must be finite and > 0 [s]");
}

}  // namespace

ScenarioOverride parse_override(const std::string& text) {
  const auto equals = text.find('=');
  if (equals == std::string::npos || equals == 0) {
    throw ScenarioError("override '" + text + "': must have the form dotted.key=value");
  }
  return {text.substr(0, equals), text.substr(equals + 1)};
}

std::vector<ScenarioOverride> parse_overrides(const std::vector<std::string>& texts) {
  std::vector<ScenarioOverride> parsed;
  for (const auto& text : texts) parsed.push_back(parse_override(text));
  return parsed;
}

namespace {

void apply_override(const std::string& path, YAML::Node root, const ScenarioOverride& override_) {
  std::vector<std::string> parts;
  std::stringstream keys(override_.key);
  for (std::string part; std::getline(keys, part, '.');) parts.push_back(part);
  // Walk with copies of the handles: YAML::Node assignment would overwrite, not rebind.
  std::vector<YAML::Node> chain{root};
  for (std::size_t i = 0; i + 1 < parts.size(); ++i) {
    YAML::Node next = chain.back()[parts[i]];
    // A plugin law's section is optional in the file (docs/control-laws.md): an override into
    // controllers.<plugin law> creates it.
    if (!next.IsDefined() && i == 1 && parts[0] == "controllers") {
      const ControlLaw* law = find_control_law(parts[1]);
      if (law != nullptr && law->plugin != nullptr) {
        chain.back()[parts[i]] = YAML::Node(YAML::NodeType::Map);
        next = chain.back()[parts[i]];
      }
    }
    if (!next.IsDefined() || !next.IsMap()) {
      throw ScenarioError(path + ": override key '" + override_.key + "': '" + parts[i] + "' is not a section of the file");
    }
    chain.push_back(next);
  }
  // A key the file does not have is added: the section's reader then accepts it if it is an
  // optional key (plant.torque_rate_limit, controllers.dsc.tracking_time_constant, ...) and refuses
  // it, naming it and the known keys, if it is not.
  try {
    chain.back()[parts.back()] = YAML::Load(override_.value);
  } catch (const YAML::Exception& error) {
    throw ScenarioError(path + ": override key '" + override_.key + "': value '" + override_.value +
                        "' is not valid YAML: " + error.what());
  }
}

}  // namespace

void read_loop(const Reader& r, LoopParameters& loop) {
  r.expect_keys({"command_loss", "failover_after_periods", "standby_eligible_after", "command_torque_bound", "swap"});
  const Reader loss = r.child("command_loss");
  loss.expect_keys({"hold_periods", "ramp_periods"});
  loop.command_loss.hold_periods = loss.integer("hold_periods", 0, 1000000);
  loop.command_loss.ramp_periods = loss.integer("ramp_periods", 1, 1000000);
  loop.failover_after_periods = static_cast<std::uint64_t>(r.integer("failover_after_periods", 1, 1000));
  loop.standby_eligible_after = static_cast<std::uint64_t>(r.integer("standby_eligible_after", 1, 1000000));
  loop.command_torque_bound = r.number("command_torque_bound", kPositive, "must be finite and > 0 [N m, N]");
  const Reader swap = r.child("swap");
  swap.expect_keys({"blend_periods"});
  loop.swap_blend_periods = swap.integer("blend_periods", 0, 100000);
}

Scenario load_scenario_file(const std::string& path, const std::vector<ScenarioOverride>& overrides) {
  YAML::Node root;
  try {
    root = YAML::LoadFile(path);
  } catch (const YAML::BadFile&) {
    throw ScenarioError(path + ": cannot open the scenario file");
  } catch (const YAML::Exception& error) {
    throw ScenarioError(path + ": not valid YAML: " + error.what());
  }
  for (const auto& override_ : overrides) apply_override(path, root, override_);
  const Reader r(path, root);
  r.expect_keys({"name", "description", "control_period_s", "duration_s", "initial_state", "model", "plant",
                 "controllers", "trajectories", "loop"});
  Scenario s;
  s.source_path = path;
  s.name = r.string("name");
  s.description = r.has("description") ? r.string("description") : "";
  s.control_period_s = r.number("control_period_s", kPositive, "the control period must be finite and > 0 [s]");
  s.duration_s = r.number("duration_s", kPositive, "must be finite and > 0 [s]");
  const Reader initial = r.child("initial_state");
  initial.expect_keys({"position", "velocity"});
  s.initial_state.position = initial.joints("position", kFinite, "must be finite");
  s.initial_state.velocity = initial.joints("velocity", kFinite, "must be finite");
  read_model(r.child("model"), s.plant.model);
  const ScaraParameters nominal = s.plant.model;  // before plant.link_mass_scale makes the arm differ
  read_plant(r.child("plant"), s.plant);
  read_controllers(r.child("controllers"), s);
  s.controllers.dsc.nominal_model = nominal;
  s.controllers.ctc.nominal_model = nominal;
  read_trajectories(r.child("trajectories"), s.trajectories);
  read_loop(r.child("loop"), s.loop);
  // Backstop: the cores' own validators (they cover cross-field rules too).
  if (auto error = validate(s.plant)) r.fail("plant", *error);
  if (auto error = validate(s.controllers.dsc)) r.fail("controllers.dsc", *error);
  if (auto error = validate(s.controllers.fadsc)) r.fail("controllers.fadsc", *error);
  if (auto error = validate(s.controllers.ctc, s.control_period_s)) r.fail("controllers.ctc", *error);
  if (auto error = validate(s.trajectories)) r.fail("trajectories", *error);
  return s;
}

std::string resolve_scenario_path(const std::string& name_or_path, const std::string& directory) {
  const bool is_path = name_or_path.find('/') != std::string::npos ||
                       (name_or_path.size() > 5 && name_or_path.substr(name_or_path.size() - 5) == ".yaml");
  return is_path ? name_or_path : directory + "/" + name_or_path + ".yaml";
}

void disable_disturbance(Scenario& scenario) {
  scenario.plant.friction.enabled = false;
  scenario.plant.uncertainty.enabled = false;
}

}  // namespace scara

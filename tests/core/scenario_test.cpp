#include <cmath>
#include <fstream>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include "scratch.hpp"
#include "test_support.hpp"

namespace scara {
namespace {

std::string read_text(const std::string& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

// Writes the default scenario with `from` replaced by `to` and returns the new file's path.
std::string variant(const std::string& name, const std::string& from, const std::string& to) {
  std::string text = read_text(test::scenario_path("default"));
  const auto at = text.find(from);
  EXPECT_NE(at, std::string::npos) << "'" << from << "' not in default.yaml";
  if (at != std::string::npos) text.replace(at, from.size(), to);
  const std::string path = (test::scratch_dir("scenarios") / ("scenario_" + name + ".yaml")).string();
  std::ofstream(path) << text;
  return path;
}

// Expects loading `path` to fail with a message naming the file, the key and the rule.
void expect_rejected(const std::string& path, const std::string& key, const std::string& rule) {
  try {
    load_scenario_file(path);
    ADD_FAILURE() << path << " was accepted";
  } catch (const ScenarioError& error) {
    const std::string message = error.what();
    EXPECT_NE(message.find(path), std::string::npos) << message;
    EXPECT_NE(message.find("'" + key + "'"), std::string::npos) << message;
    EXPECT_NE(message.find(rule), std::string::npos) << message;
  }
}

TEST(Scenario, BothShippedScenariosLoad) {
  EXPECT_EQ(test::shipped_scenario("default").name, "default");
  EXPECT_EQ(test::shipped_scenario("paper").name, "paper");
}

TEST(Scenario, PaperScenarioHoldsThePapersNumbers) {
  const Scenario s = test::shipped_scenario("paper");
  EXPECT_DOUBLE_EQ(s.control_period_s, 0.001);
  EXPECT_DOUBLE_EQ(s.plant.model.link1_mass, 10.0);
  EXPECT_DOUBLE_EQ(s.plant.model.link2_length, 0.25);
  EXPECT_DOUBLE_EQ(s.plant.friction.static_(3), 100.0);
  EXPECT_DOUBLE_EQ(s.plant.friction.stribeck_velocity(2), 0.15);
  EXPECT_DOUBLE_EQ(s.plant.uncertainty.inertia_fraction, 0.2);
  EXPECT_DOUBLE_EQ(s.controllers.fadsc.second_surface_gain, 50.0);
  EXPECT_DOUBLE_EQ(s.controllers.fadsc.leakage, 15.0);
  EXPECT_DOUBLE_EQ(s.controllers.fadsc.adaptation_gain, 200.0);
  EXPECT_DOUBLE_EQ(s.controllers.fadsc.filter_time_constant, 0.01);
  EXPECT_DOUBLE_EQ(s.trajectories.triangle.slope(2), 0.16);
  EXPECT_EQ(s.controllers.fadsc.inputs.size(), 4u);
  EXPECT_EQ(s.plant.model.drive_inertia, JointVector::Zero());
}

TEST(Scenario, DefaultDiffersFromThePaperInExactlyTheThreeDocumentedValues) {
  Scenario changed = test::shipped_scenario("default");
  const Scenario paper = test::shipped_scenario("paper");
  EXPECT_DOUBLE_EQ(changed.plant.model.drive_inertia(3), 0.05);
  EXPECT_DOUBLE_EQ(changed.controllers.fadsc.leakage, 0.1);
  EXPECT_DOUBLE_EQ(changed.controllers.fadsc.adaptation_gain, 3e4);
  // Undo the three changes: the scenario files must then be the same apart from name/description.
  std::string text = read_text(test::scenario_path("default"));
  std::string literal = read_text(test::scenario_path("paper"));
  const auto body = [](const std::string& t) { return t.substr(t.find("control_period_s")); };
  const auto strip = [](std::string t) {
    std::string out;
    std::istringstream lines(t);
    for (std::string line; std::getline(lines, line);) out += line.substr(0, line.find('#')) + "\n";
    return out;
  };
  std::string undone = strip(body(text));
  for (const auto& [from, to] : {std::pair<std::string, std::string>{"[0.0, 0.0, 0.0, 0.05]", "[0.0, 0.0, 0.0, 0.0]"},
                                 {"m: 30000.0", "m: 200.0"},
                                 {"k: 0.1 ", "k: 15.0"}}) {
    const auto at = undone.find(from);
    ASSERT_NE(at, std::string::npos) << from;
    undone.replace(at, from.size(), to);
  }
  const auto squash = [](std::string t) {
    std::string out;
    for (char c : t) if (c != ' ') out += c;
    return out;
  };
  EXPECT_EQ(squash(undone), squash(strip(body(literal))));
}

TEST(ScenarioValidation, NamesTheFileKeyAndRule) {
  expect_rejected(variant("unknown", "  fadsc:\n", "    gain: 3\n  fadsc:\n"),
                  "controllers.dsc.gain", "unknown key");
  expect_rejected(variant("type", "c2: 50.0", "c2: fifty"), "controllers.dsc.c2", "must be a number");
  expect_rejected(variant("filter", "u: 0.01        # filter coefficient", "u: 0.6667"), "controllers.dsc.u", "2/3");
  expect_rejected(variant("gain", "c2: 50.0", "c2: -50.0"), "controllers.dsc.c2", "> 0");
  expect_rejected(variant("period", "control_period_s: 0.001", "control_period_s: 0"), "control_period_s", "> 0");
  expect_rejected(variant("ctc_kd", "kd: [400.0, 400.0, 400.0, 400.0]", "kd: [400.0, 400.0, 400.0, 2500.0]"),
                  "controllers.ctc", "kd[3] must satisfy kd T < 2");
  expect_rejected(variant("ctc_kp", "kp: [40000.0, 40000.0, 40000.0, 40000.0]", "kp: [40000.0, 0.0, 40000.0, 40000.0]"),
                  "controllers.ctc.kp[1]", "> 0");
  expect_rejected(variant("ctc_missing", "  ctc:", "  ctc_gone:"), "controllers.ctc_gone", "unknown key (known here: ctc, dsc, fadsc)");
  expect_rejected(variant("missing", "  gravity: 9.81\n", ""), "model.gravity", "required");
  expect_rejected(variant("list", "static: [19.0, 19.0, 9.5, 100.0]", "static: [19.0, 19.0, 9.5]"),
                  "plant.friction.static", "list of 4 numbers");
  expect_rejected(variant("signal", "inputs: [q1, q2, q3, q4]", "inputs: [q1, q2, q3, z4]"),
                  "controllers.fadsc.inputs[3]", "unknown signal");
  expect_rejected(variant("bool", "  friction:\n    enabled: true", "  friction:\n    enabled: maybe"),
                  "plant.friction.enabled", "true or false");
}

// The optional keys of the bumpless issue: off or their defaults when absent, read when given,
// refused with the key and the rule when wrong, and settable with --set although the file lacks them.
TEST(Scenario, OptionalSlewLimitAndTrackingTimeConstants) {
  const Scenario shipped = test::shipped_scenario("default");
  EXPECT_FALSE(std::isfinite(shipped.plant.torque_rate_limit(0))) << "the drive's slew limit is off by default";
  EXPECT_DOUBLE_EQ(shipped.controllers.dsc.tracking_time_constant, 0.2);
  EXPECT_DOUBLE_EQ(shipped.controllers.ctc.tracking_time_constant, 0.2);
  EXPECT_DOUBLE_EQ(shipped.controllers.fadsc.tracking_time_constant, 0.5);
  const Scenario set = load_scenario_file(
      test::scenario_path("default"),
      parse_overrides({"plant.torque_rate_limit=[5, 5, 2, 50]", "controllers.dsc.tracking_time_constant=0.1",
                       "controllers.fadsc.tracking_time_constant=1.5"}));
  EXPECT_EQ(set.plant.torque_rate_limit, JointVector(5.0, 5.0, 2.0, 50.0));
  EXPECT_DOUBLE_EQ(set.controllers.dsc.tracking_time_constant, 0.1);
  EXPECT_DOUBLE_EQ(set.controllers.fadsc.tracking_time_constant, 1.5);
  expect_rejected(variant("rate", "  torque_limit: [.inf, .inf, .inf, .inf]\n",
                          "  torque_limit: [.inf, .inf, .inf, .inf]\n  torque_rate_limit: [1, 1, -1, 1]\n"),
                  "plant.torque_rate_limit[2]", "> 0");
  expect_rejected(variant("tracking", "    u: 0.01        # filter coefficient\n",
                          "    u: 0.01        # filter coefficient\n    tracking_time_constant: 0\n"),
                  "controllers.dsc.tracking_time_constant", "> 0");
  try {
    load_scenario_file(test::scenario_path("default"), parse_overrides({"plant.torque_rate_limits=[1, 1, 1, 1]"}));
    ADD_FAILURE() << "a misspelt optional key was accepted";
  } catch (const ScenarioError& error) {
    EXPECT_NE(std::string(error.what()).find("'plant.torque_rate_limits': unknown key"), std::string::npos) << error.what();
  }
}

TEST(ScenarioValidation, ReportsAMissingFileAndBrokenYaml) {
  EXPECT_THROW(load_scenario_file("/nonexistent/x.yaml"), ScenarioError);
  const std::string broken = (test::scratch_dir("scenarios") / "broken.yaml").string();
  std::ofstream(broken) << "name: [unclosed\n";
  try {
    load_scenario_file(broken);
    ADD_FAILURE() << "broken YAML accepted";
  } catch (const ScenarioError& error) {
    EXPECT_NE(std::string(error.what()).find("not valid YAML"), std::string::npos) << error.what();
  }
}

}  // namespace
}  // namespace scara

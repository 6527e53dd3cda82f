// The fault campaign, part 4 (docs/fault-campaign.md): deploy/scenarios/default.yaml and
// deploy/dds/topics.yaml fuzzed key by key. The YAML tree is walked; for every key (and the first
// item of every list) the variants are: removed, wrong type (a string where a number or a flag is,
// a map where a scalar or a list is, a scalar where a map is, a list where a scalar is), non-finite
// (.nan, .inf, -.inf) and out of range (negative, zero) for numbers, and an unknown extra key in
// every map. Each variant is run through the real binary (scara_inproc for the scenario,
// scara_plant for topics.yaml) and must be refused: non-zero exit, no signal, no report.json /
// trace.csv left behind, and the message names the file and the dotted key. The variants a loader
// accepts (legitimately: optional keys, ranges that allow the value) are compared with the list
// kAccepted* below, which docs/fault-campaign.md reproduces: an accepted variant that is not on the
// list, or a listed one that is now refused, fails the test.
#include <sys/wait.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <variant>

#include <yaml-cpp/yaml.h>

#include "fault_support.hpp"

namespace scara::test {
namespace {

using Step = std::variant<std::string, std::size_t>;
using Path = std::vector<Step>;

std::string dotted(const Path& path) {
  std::string out;
  for (const auto& step : path) {
    if (const auto* key = std::get_if<std::string>(&step)) {
      if (!out.empty()) out += '.';
      out += *key;
    } else {
      out += "[" + std::to_string(std::get<std::size_t>(step)) + "]";
    }
  }
  return out;
}

// Every key of every map, and the first item of every list, depth first.
void walk(const YAML::Node& node, Path path, std::vector<Path>& out) {
  if (!path.empty()) out.push_back(path);
  if (node.IsMap()) {
    for (const auto& entry : node) {
      Path next = path;
      next.emplace_back(entry.first.Scalar());
      walk(entry.second, next, out);
    }
  } else if (node.IsSequence() && node.size() > 0) {
    Path next = path;
    next.emplace_back(std::size_t{0});
    walk(node[0], next, out);
  }
}

// The node at `path` in `root` (a handle into it: assigning to it changes root).
YAML::Node at(YAML::Node root, const Path& path, std::size_t depth) {
  std::vector<YAML::Node> chain{root};  // copies of handles: YAML::Node assignment would overwrite
  for (std::size_t i = 0; i < depth; ++i) {
    const auto& step = path[i];
    if (const auto* key = std::get_if<std::string>(&step)) {
      chain.push_back(chain.back()[*key]);
    } else {
      chain.push_back(chain.back()[std::get<std::size_t>(step)]);
    }
  }
  return chain.back();
}

bool is_number(const YAML::Node& n) {
  if (!n.IsScalar() || n.Tag() == "!") return false;
  try {
    (void)n.as<double>();
    return true;
  } catch (const YAML::Exception&) {
    return false;
  }
}
bool is_flag(const YAML::Node& n) { return n.IsScalar() && (n.Scalar() == "true" || n.Scalar() == "false"); }

struct Variant {
  std::string key;   // the dotted key the message must name
  std::string kind;  // removed, string, map, list, scalar, nan, inf, -inf, negative, zero, extra_key
  std::string text;  // the whole file
};

std::vector<Variant> variants_of(const std::string& file) {
  const YAML::Node original = YAML::LoadFile(file);
  std::vector<Path> paths;
  walk(original, {}, paths);
  std::vector<Variant> out;
  const auto emit = [&](const YAML::Node& root, const std::string& key, const std::string& kind) {
    YAML::Emitter e;
    e << root;
    out.push_back({key, kind, std::string(e.c_str()) + "\n"});
  };
  const auto with = [&](const Path& path, const std::string& kind, const YAML::Node& value) {
    YAML::Node root = YAML::Clone(original);
    at(root, path, path.size()) = value;
    emit(root, dotted(path), kind);
  };
  {
    YAML::Node root = YAML::Clone(original);
    root["fuzz_extra_key"] = 1;
    emit(root, "fuzz_extra_key", "extra_key");
  }
  for (const Path& path : paths) {
    const YAML::Node node = at(YAML::Clone(original), path, path.size());
    const Path parent(path.begin(), path.end() - 1);
    {  // removed
      YAML::Node root = YAML::Clone(original);
      YAML::Node holder = at(root, path, path.size() - 1);
      if (const auto* key = std::get_if<std::string>(&path.back())) {
        holder.remove(*key);
        emit(root, dotted(path), "removed");
      } else {
        YAML::Node shorter(YAML::NodeType::Sequence);
        for (std::size_t i = 1; i < holder.size(); ++i) shorter.push_back(holder[i]);
        at(root, parent, parent.size()) = shorter;
        emit(root, dotted(parent), "removed");  // a list one item short: the list is named
      }
    }
    YAML::Node map(YAML::NodeType::Map);
    map["fuzz"] = 1;
    YAML::Node list(YAML::NodeType::Sequence);
    list.push_back(1);
    list.push_back(2);
    if (node.IsMap()) {
      with(path, "scalar", YAML::Node("fuzz"));
      with(path, "list", list);
      YAML::Node root = YAML::Clone(original);
      at(root, path, path.size())["fuzz_extra_key"] = 1;
      emit(root, dotted(path) + ".fuzz_extra_key", "extra_key");
    } else if (node.IsSequence()) {
      with(path, "scalar", YAML::Node("fuzz"));
      with(path, "map", map);
    } else if (is_flag(node)) {
      with(path, "string", YAML::Node("fuzz"));
      with(path, "number", YAML::Node(5));
      with(path, "map", map);
    } else if (is_number(node)) {
      with(path, "string", YAML::Node("fuzz"));
      with(path, "map", map);
      with(path, "list", list);
      for (const char* nonfinite : {".nan", ".inf", "-.inf"}) with(path, nonfinite, YAML::Load(nonfinite));
      const double value = node.as<double>();
      with(path, "negative", YAML::Node(value > 0.0 ? -value : -1.0));
      with(path, "zero", YAML::Node(0));
    } else {  // a string
      with(path, "map", map);
      with(path, "list", list);
    }
  }
  return out;
}

struct RunResult {
  int code = -1;     // exit status, 128 + signal, -1 timeout
  bool signaled = false;
  std::string log;
};

RunResult run_variant(const std::vector<std::string>& argv, const std::string& log) {
  Child child(argv, log);
  RunResult r;
  r.code = child.wait(60);
  if (r.code == -1) child.stop();
  r.log = read_file(log);
  r.signaled = r.code > 128 || r.code == -1;
  EXPECT_TRUE(group_gone(child.pid()));
  return r;
}

struct Result {
  std::set<std::string> accepted;  // "key kind"
  int refused = 0;
};

// Runs every variant of `file` through `command(variant_path, out_dir)`; `refused(run)` says
// whether the binary refused the file (as opposed to accepting it and going on).
Result fuzz(const std::string& name, const std::string& file,
            const std::function<std::vector<std::string>(const std::string&, const std::string&)>& command,
            const std::function<bool(const RunResult&)>& refused) {
  const std::string dir = fresh_dir("fault/" + name);
  const auto variants = variants_of(file);
  EXPECT_GT(variants.size(), 50U);
  Result result;
  for (std::size_t i = 0; i < variants.size(); ++i) {
    const Variant& v = variants[i];
    const std::string base = dir + "/" + std::to_string(i);
    const std::string path = base + ".yaml";
    std::ofstream(path) << v.text;
    const std::string out = base + "-out";
    const RunResult r = run_variant(command(path, out), base + ".log");
    const std::string what = v.key + " " + v.kind;
    EXPECT_FALSE(r.signaled) << what << ": crashed or hung (status " << r.code << ")\n" << r.log;
    if (!refused(r)) {
      result.accepted.insert(what);
      continue;
    }
    ++result.refused;
    EXPECT_NE(r.code, 0) << what;
    // The message names the file and the dotted key.
    EXPECT_NE(r.log.find(path), std::string::npos) << what << ": the message does not name the file\n" << r.log;
    // An item's variant may be refused by a rule on its whole list (e.g. min < max), a list one
    // short by the rule tying it to its sibling (amplitudes / angular_frequencies).
    const std::string list_key = v.key.substr(0, v.key.rfind('['));
    const bool named = r.log.find("'" + v.key + "'") != std::string::npos ||
                       r.log.find("'" + list_key + "'") != std::string::npos ||
                       (what == "trajectories.mixed_sine.amplitudes removed" &&
                        r.log.find("'trajectories.mixed_sine.angular_frequencies': must have as many entries as "
                                   "amplitudes") != std::string::npos);
    EXPECT_TRUE(named) << what << ": the message does not name the key\n" << r.log;
    // Nothing claims to be a result.
    EXPECT_FALSE(std::filesystem::exists(out + "/report.json")) << what;
    EXPECT_FALSE(std::filesystem::exists(out + "/trace.csv")) << what;
  }
  std::printf("[ fuzz ] %s: %zu variants, %d refused naming file and key, %zu accepted:\n", file.c_str(),
              variants.size(), result.refused, result.accepted.size());
  for (const auto& a : result.accepted) std::printf("[ fuzz ]   accepted: %s\n", a.c_str());
  return result;
}

void expect_accepted(const Result& result, const std::set<std::string>& expected) {
  for (const auto& a : result.accepted) EXPECT_EQ(expected.count(a), 1U) << "accepted but not on the list: " << a;
  for (const auto& e : expected) EXPECT_EQ(result.accepted.count(e), 1U) << "on the list but now refused: " << e;
}

// Accepted by the scenario loader, and why that is right (docs/fault-campaign.md).
const std::set<std::string> kAcceptedScenario = {
    // optional keys
    "description removed", "model.base_height removed",
    // a list one item short that is still valid (inputs: 1..12 signals; centres: 1..9 sets)
    "controllers.fadsc.inputs removed", "controllers.fadsc.sets.centres removed",
    // zero allowed (>= 0): leakage, gravity, tool radius, drive inertia, friction coefficients, positions
    "controllers.fadsc.k zero", "model.gravity zero", "model.tool_radius zero", "model.drive_inertia[0] zero",
    "plant.friction.coulomb[0] zero", "plant.friction.static[0] zero", "plant.friction.viscous[0] zero",
    "loop.swap.blend_periods zero",  // B = 0: a swap switches at once
    // any finite value is meaningful (signed quantities)
    "controllers.fadsc.sets.centres[0] negative", "controllers.fadsc.sets.centres[0] zero",
    "initial_state.position[0] negative", "initial_state.position[0] zero", "initial_state.velocity[0] negative",
    "initial_state.velocity[0] zero", "model.base_height negative", "model.base_height zero",
    "plant.uncertainty.angular_frequency negative", "plant.uncertainty.angular_frequency zero",
    "plant.uncertainty.coriolis_fraction negative", "plant.uncertainty.coriolis_fraction zero",
    "plant.uncertainty.gravity_fraction negative", "plant.uncertainty.gravity_fraction zero",
    "plant.uncertainty.inertia_fraction negative", "plant.uncertainty.inertia_fraction zero",  // |v| < 1
    "trajectories.mixed_sine.amplitudes[0] negative", "trajectories.mixed_sine.amplitudes[0] zero",
    "trajectories.mixed_sine.angular_frequencies[0] negative", "trajectories.mixed_sine.angular_frequencies[0] zero",
    "trajectories.triangle.slopes[0] negative", "trajectories.triangle.slopes[0] zero",
    // infinities that mean "no limit" (documented in the file)
    "plant.stroke_limits[0] -.inf", "plant.stroke_limits[0] negative", "plant.stroke_limits[0] zero",
    "plant.torque_limit[0] .inf",
    // H = 0: no hold, the ramp starts at the first period without a command (docs/loop-decisions.md)
    "loop.command_loss.hold_periods zero",
    // optional: without it the arm's link masses are the model's (docs/scenarios.md)
    "plant.link_mass_scale removed",
};

TEST(FaultConfigFuzz, ScenarioEveryKeyVariantIsRefusedNamingFileAndKey) {
  const auto result = fuzz(
      "fuzz_scenario", kSource + "/deploy/scenarios/default.yaml",
      [](const std::string& path, const std::string& out) {
        return std::vector<std::string>{kBuild + "/components/inproc/scara_inproc", "--scenario", path, "--out", out,
                                        "--duration", "0.01", "--quiet"};
      },
      [](const RunResult& r) { return r.code != 0; });
  expect_accepted(result, kAcceptedScenario);
}

const std::set<std::string> kAcceptedTopics = {
    "domain_id zero",                        // domain 0 is a valid DDS domain
    "loop.accepted_controller_ids removed",  // seven accepted ids instead of eight
    // optional: without it the topic's reader_profile is used on the realtime clock too
    "topics.command.realtime_reader_profile removed",
    "topics.state.realtime_reader_profile removed",
    "topics.state.lockstep_reader_profile removed",
    "topics.observed_state.realtime_reader_profile removed",
    "topics.observed_state.lockstep_reader_profile removed",
};

TEST(FaultConfigFuzz, TopicsEveryKeyVariantIsRefusedNamingFileAndKey) {
  const auto result = fuzz(
      "fuzz_topics", kTopics,
      [](const std::string& path, const std::string&) {
        return std::vector<std::string>{kBuild + "/components/nodes/plant/scara_plant", "--scenario",
                                        kSource + "/deploy/scenarios/default.yaml", "--dds-config", path, "--domain",
                                        "170", "--discovery-timeout", "0.2"};
      },
      // Refused: the config error (exit 2 naming the config). Accepted: it went on to DDS (and,
      // alone on its domain, gave up waiting for the others: exit 4), or failed there.
      [](const RunResult& r) { return r.log.find("DDS config '") != std::string::npos; });
  expect_accepted(result, kAcceptedTopics);
}

}  // namespace
}  // namespace scara::test

#include "scara/dds/config.hpp"

#include <cmath>
#include <initializer_list>
#include <set>

#include <yaml-cpp/yaml.h>

namespace scara::dds {
namespace {

[[noreturn]] void fail(const std::string& path, const std::string& key, const std::string& rule) {
  throw ConfigError("DDS config '" + path + "': key '" + key + "': " + rule);
}

// `full` minus its last component: the section a key lives in ("" at the top level).
std::string section_of(const std::string& full) {
  const auto dot = full.rfind('.');
  return dot == std::string::npos ? std::string() : full.substr(0, dot);
}

YAML::Node child(const YAML::Node& node, const std::string& key, const std::string& path, const std::string& full) {
  // A section that is not a mapping (e.g. `loop: 3`) is named here; yaml-cpp would throw an
  // anonymous "bad subscript" from node[key].
  if (!node.IsMap()) {
    const std::string section = section_of(full);
    fail(path, section.empty() ? std::string("(top level)") : section, "must be a mapping");
  }
  const YAML::Node value = node[key];
  if (!value || value.IsNull()) fail(path, full, "is required");
  return value;
}

// Strict like the scenario loader: a key this file does not know is an error (a typo would
// otherwise silently leave the default in force). `section` is the dotted path of `node`.
void expect_keys(const YAML::Node& node, const std::string& section, std::initializer_list<const char*> allowed,
                 const std::string& path) {
  if (!node.IsMap()) fail(path, section.empty() ? std::string("(top level)") : section, "must be a mapping");
  const std::set<std::string> names(allowed.begin(), allowed.end());
  for (const auto& entry : node) {
    const std::string key = entry.first.IsScalar() ? entry.first.Scalar() : std::string("?");
    if (names.count(key) == 0) {
      std::string list;
      for (const auto& name : names) list += (list.empty() ? "" : ", ") + name;
      fail(path, section.empty() ? key : section + "." + key, "unknown key (known here: " + list + ")");
    }
  }
}

std::string text(const YAML::Node& node, const std::string& key, const std::string& path, const std::string& full) {
  const YAML::Node value = child(node, key, path, full);
  if (!value.IsScalar() || value.as<std::string>().empty()) fail(path, full, "must be a non-empty string");
  return value.as<std::string>();
}

int integer(const YAML::Node& node, const std::string& key, const std::string& path, const std::string& full,
            int minimum, int maximum) {
  const YAML::Node value = child(node, key, path, full);
  int result = 0;
  if (!value.IsScalar()) fail(path, full, "must be an integer");
  try {
    result = value.as<int>();
  } catch (const YAML::Exception&) {
    fail(path, full, "must be an integer");
  }
  if (result < minimum || result > maximum) {
    fail(path, full, "must be in " + std::to_string(minimum) + ".." + std::to_string(maximum) + ", got " +
                         std::to_string(result));
  }
  return result;
}


TopicConfig topic(const YAML::Node& topics, const std::string& key, const std::string& path) {
  const YAML::Node node = child(topics, key, path, "topics." + key);
  expect_keys(node, "topics." + key, {"name", "writer_profile", "reader_profile", "realtime_reader_profile", "lockstep_reader_profile"}, path);
  TopicConfig result;
  result.name = text(node, "name", path, "topics." + key + ".name");
  result.writer_profile = text(node, "writer_profile", path, "topics." + key + ".writer_profile");
  result.reader_profile = text(node, "reader_profile", path, "topics." + key + ".reader_profile");
  // Optional: the reader profile used when the loop runs on the realtime clock (docs/dds.md).
  result.realtime_reader_profile = node["realtime_reader_profile"]
                                       ? text(node, "realtime_reader_profile", path,
                                              "topics." + key + ".realtime_reader_profile")
                                       : result.reader_profile;
  // Optional: the reader profile of the loop's own readers on the lockstep clock (docs/dds.md).
  result.lockstep_reader_profile = node["lockstep_reader_profile"]
                                       ? text(node, "lockstep_reader_profile", path,
                                              "topics." + key + ".lockstep_reader_profile")
                                       : result.reader_profile;
  return result;
}

// The 'topics:' block: every key present, none unknown.
void read_topics(const YAML::Node& topics, const std::string& path, DdsConfig& config) {
  expect_keys(topics, "topics",
              {"reference", "state", "observed_state", "command", "controller_status", "metrics", "monitor_status",
               "promotion", "arbitration", "decision"},
              path);
  config.reference = topic(topics, "reference", path);
  config.state = topic(topics, "state", path);
  config.observed_state = topic(topics, "observed_state", path);
  config.command = topic(topics, "command", path);
  config.controller_status = topic(topics, "controller_status", path);
  config.metrics = topic(topics, "metrics", path);
  config.monitor_status = topic(topics, "monitor_status", path);
  config.promotion = topic(topics, "promotion", path);
  config.arbitration = topic(topics, "arbitration", path);
  config.decision = topic(topics, "decision", path);
}
}  // namespace

DdsConfig load_dds_config(const std::string& path) {
  YAML::Node root;
  try {
    root = YAML::LoadFile(path);
  } catch (const YAML::BadFile&) {
    throw ConfigError("DDS config '" + path + "': cannot be read (missing file?)");
  } catch (const YAML::Exception& error) {
    throw ConfigError("DDS config '" + path + "': not valid YAML: " + error.what());
  }
  DdsConfig config;
  config.source_path = path;
  expect_keys(root, "", {"domain_id", "participant_profile", "topics", "monitor_reader_profile", "watch_reader_profile", "dashboard_reader_profile", "loop"}, path);
  config.domain_id = integer(root, "domain_id", path, "domain_id", 0, 232);
  config.participant_profile = text(root, "participant_profile", path, "participant_profile");
  read_topics(child(root, "topics", path, "topics"), path, config);
  config.monitor_reader_profile = text(root, "monitor_reader_profile", path, "monitor_reader_profile");
  config.watch_reader_profile = text(root, "watch_reader_profile", path, "watch_reader_profile");
  config.dashboard_reader_profile = text(root, "dashboard_reader_profile", path, "dashboard_reader_profile");
  const YAML::Node loop = child(root, "loop", path, "loop");
  expect_keys(loop, "loop",
              {"reference_lookahead", "lockstep_monitor_window", "accepted_controller_ids"},
              path);
  config.reference_lookahead = integer(loop, "reference_lookahead", path, "loop.reference_lookahead", 1, 60);
  config.lockstep_monitor_window =
      integer(loop, "lockstep_monitor_window", path, "loop.lockstep_monitor_window", 1, 100000);
  const YAML::Node ids = child(loop, "accepted_controller_ids", path, "loop.accepted_controller_ids");
  if (!ids.IsSequence() || ids.size() == 0) {
    fail(path, "loop.accepted_controller_ids", "must be a non-empty list of integers");
  }
  for (std::size_t i = 0; i < ids.size(); ++i) {
    const std::string item = "loop.accepted_controller_ids[" + std::to_string(i) + "]";
    std::int32_t id = 0;
    if (!ids[i].IsScalar()) fail(path, item, "must be an integer in 1..2147483647");
    try {
      id = ids[i].as<std::int32_t>();
    } catch (const YAML::Exception&) {
      fail(path, item, "must be an integer in 1..2147483647, got '" + ids[i].Scalar() + "'");
    }
    // Ids are positive: -1 means "no controller" in the plant's and the monitor's bookkeeping.
    if (id < 1) fail(path, item, "must be an integer in 1..2147483647, got " + std::to_string(id));
    for (const std::int32_t seen : config.accepted_controller_ids) {
      if (seen == id) fail(path, item, "duplicate id " + std::to_string(id));
    }
    config.accepted_controller_ids.push_back(id);
  }
  return config;
}

int resolve_domain(int cli_domain, const DdsConfig& config) {
  const int domain = cli_domain < 0 ? config.domain_id : cli_domain;
  if (domain > 232) {
    throw ConfigError("--domain: must be in 0..232, got " + std::to_string(domain));
  }
  return domain;
}

}  // namespace scara::dds

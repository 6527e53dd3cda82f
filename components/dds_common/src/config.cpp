#include "scara/dds/config.hpp"

#include <yaml-cpp/yaml.h>

namespace scara::dds {
namespace {

[[noreturn]] void fail(const std::string& path, const std::string& key, const std::string& rule) {
  throw ConfigError("DDS config '" + path + "': key '" + key + "': " + rule);
}

YAML::Node child(const YAML::Node& node, const std::string& key, const std::string& path, const std::string& full) {
  const YAML::Node value = node[key];
  if (!value) fail(path, full, "is required");
  return value;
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
  TopicConfig result;
  result.name = text(node, "name", path, "topics." + key + ".name");
  result.writer_profile = text(node, "writer_profile", path, "topics." + key + ".writer_profile");
  result.reader_profile = text(node, "reader_profile", path, "topics." + key + ".reader_profile");
  // Optional: the reader profile used when the loop runs on the realtime clock (docs/dds.md).
  result.realtime_reader_profile = node["realtime_reader_profile"]
                                       ? text(node, "realtime_reader_profile", path,
                                              "topics." + key + ".realtime_reader_profile")
                                       : result.reader_profile;
  return result;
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
  config.domain_id = integer(root, "domain_id", path, "domain_id", 0, 232);
  config.participant_profile = text(root, "participant_profile", path, "participant_profile");
  const YAML::Node topics = child(root, "topics", path, "topics");
  config.reference = topic(topics, "reference", path);
  config.state = topic(topics, "state", path);
  config.command = topic(topics, "command", path);
  config.controller_status = topic(topics, "controller_status", path);
  config.metrics = topic(topics, "metrics", path);
  config.monitor_status = topic(topics, "monitor_status", path);
  config.promotion = topic(topics, "promotion", path);
  config.arbitration = topic(topics, "arbitration", path);
  config.monitor_reader_profile = text(root, "monitor_reader_profile", path, "monitor_reader_profile");
  const YAML::Node loop = child(root, "loop", path, "loop");
  config.reference_lookahead = integer(loop, "reference_lookahead", path, "loop.reference_lookahead", 1, 60);
  config.lockstep_monitor_window =
      integer(loop, "lockstep_monitor_window", path, "loop.lockstep_monitor_window", 1, 100000);
  const YAML::Node ids = child(loop, "accepted_controller_ids", path, "loop.accepted_controller_ids");
  if (!ids.IsSequence() || ids.size() == 0) {
    fail(path, "loop.accepted_controller_ids", "must be a non-empty list of integers");
  }
  for (std::size_t i = 0; i < ids.size(); ++i) {
    try {
      config.accepted_controller_ids.push_back(ids[i].as<std::int32_t>());
    } catch (const YAML::Exception&) {
      fail(path, "loop.accepted_controller_ids", "must be a non-empty list of integers");
    }
  }
  config.failover_after_periods =
      integer(loop, "failover_after_periods", path, "loop.failover_after_periods", 1, 1000);
  config.standby_eligible_after =
      integer(loop, "standby_eligible_after", path, "loop.standby_eligible_after", 1, 1000000);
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

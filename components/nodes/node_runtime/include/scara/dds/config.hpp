#pragma once
// deploy/dds/topics.yaml: topic names, QoS profile per endpoint, default domain and loop settings.
// Every node reads it; no component carries a topic name, a QoS or a domain id of its own.

#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

namespace scara::dds {

class ConfigError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct TopicConfig {
  std::string name;
  std::string writer_profile;
  std::string reader_profile;
  // The reader profile on the realtime clock; reader_profile unless the config names another.
  // The loop's critical path (state -> controller, command -> plant) reads BEST_EFFORT there:
  // a lost sample is a counted deadline miss anyway, and a reliable reader costs ~35 us per
  // round trip (docs/benchmarks.md).
  std::string realtime_reader_profile;
  // The reader profile of the loop's own readers on the lockstep clock; reader_profile unless the
  // config names another. The state readers (controller, trajgen) read BEST_EFFORT there too: the
  // plant re-sends state k until every expected answer to k is in (loop/lockstep_resend.hpp), so
  // no per-sample acknowledgement is needed, and a state that never arrives stops the controller
  // by name (ControllerRunner). The command reader stays reliable: a re-sent answer would count
  // as a duplicate in the plant's figures, which must equal the in-process run's.
  std::string lockstep_reader_profile;
  const std::string& reader_profile_for(bool realtime) const {
    return realtime ? realtime_reader_profile : lockstep_reader_profile;
  }
};

struct DdsConfig {
  std::string source_path;
  int domain_id = 0;
  std::string participant_profile;
  TopicConfig reference;
  TopicConfig state;           ///< the plant -> the controllers: the critical path only
  /// State k again, written by the plant once period k closed (after its LoopDecision): what
  /// trajgen, the monitor and the dashboard feed read, so that none of them wakes while the
  /// controller computes k (docs/dds.md, "Observers off the critical path").
  TopicConfig observed_state;
  TopicConfig command;
  TopicConfig controller_status;
  TopicConfig metrics;
  TopicConfig monitor_status;
  TopicConfig promotion;
  TopicConfig arbitration;
  TopicConfig decision;
  std::string monitor_reader_profile;
  /// A watcher's readers (scara_monitor --watch, deploy/watch): VOLATILE, so that joining late
  /// replays no history through the loop's writers (a replay to a late watcher cost the
  /// deployment's own monitor a reference, DdsMonitor.WatcherAttachesLate...).
  std::string watch_reader_profile;
  std::string dashboard_reader_profile;  ///< scara_dashboard_feed's loop readers (best effort: loss is shown, never waited for)
  int reference_lookahead = 32;
  int lockstep_monitor_window = 128;
  std::vector<std::int32_t> accepted_controller_ids;
  // The loop decisions (failover, eligibility, torque bound, command loss) are the scenario's
  // `loop:` section: the same in every mode (docs/loop-decisions.md).
};

// Throws ConfigError naming the file, the key and the rule.
DdsConfig load_dds_config(const std::string& path);

// A domain id from --domain (negative: "use the config's default"); throws ConfigError if it is
// outside 0..232 (the range RTPS port mapping allows).
int resolve_domain(int cli_domain, const DdsConfig& config);

}  // namespace scara::dds

#pragma once
// Cyclone DDS plumbing of the Cyclone processes (scara_cyclone_controller, scara_cyclone_observer):
// the participant, created only from the loopback config named by CYCLONEDDS_URI, and the QoS of
// each endpoint, translated from the same XML profiles the Fast DDS nodes load
// (deploy/dds/fastdds_profiles.xml, profile names from deploy/dds/topics.yaml). No topic name, QoS
// or domain id lives in code. docs/interop.md.

#include <dds/dds.h>

#include <map>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>

#include "scara/dds/config.hpp"

namespace scara::cyclone {

class CycloneError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

inline constexpr const char* kConfigEnvironment = "CYCLONEDDS_URI";

// The config file CYCLONEDDS_URI names (a path, optionally file://). Throws CycloneError when the
// variable is unset or empty, holds inline XML or a list, or names no regular file: a Cyclone
// participant must never run on Cyclone's builtin defaults (multicast on every interface).
std::string require_cyclone_config();

// One endpoint's QoS as the Fast DDS profile states it (Fast DDS defaults where it says nothing).
struct EndpointQos {
  bool reliable = false;                // reliability/kind (Fast DDS: writers RELIABLE, readers BEST_EFFORT)
  bool transient_local = false;         // durability/kind VOLATILE | TRANSIENT_LOCAL
  bool keep_all = false;                // topic/historyQos/kind
  int depth = 1;                        // topic/historyQos/depth
  bool exclusive = false;               // ownership/kind SHARED | EXCLUSIVE
  std::optional<int> strength;          // ownershipStrength/value (writers)
  std::optional<std::int64_t> deadline_ns;  // deadline/period
};

using QosPtr = std::unique_ptr<dds_qos_t, void (*)(dds_qos_t*)>;

// The <data_writer>/<data_reader> profiles of a Fast DDS 2.9 XML profiles file, translated to
// Cyclone QoS. Every element is either translated or explicitly known to have no wire effect
// (publishMode: Fast DDS's own send-thread choice); anything else is an error naming the file, the
// profile and the element, so that a new QoS in the profiles cannot be silently dropped here.
class QosProfiles {
 public:
  explicit QosProfiles(const std::string& xml_path);  // throws CycloneError

  const EndpointQos& writer(const std::string& profile) const;  // throws CycloneError if missing
  const EndpointQos& reader(const std::string& profile) const;
  const std::string& path() const noexcept { return path_; }

  // A new dds_qos_t for the endpoint, data representation fixed to XCDR1 (what Fast DDS 2.9 uses
  // for @final types).
  static QosPtr to_cyclone(const EndpointQos& qos, bool writer);

 private:
  std::string path_;
  std::map<std::string, EndpointQos> writers_, readers_;
};

// deploy/dds/fastdds_profiles.xml beside the topics config (the default of --qos-profiles).
std::string default_profiles_path(const std::string& dds_config_path);

// A participant on `domain`, its topics, readers and writers; deleting it deletes them all (no
// listener runs after the destructor returns).
class Participant {
 public:
  Participant(int domain, std::string name);  // throws CycloneError
  ~Participant();
  Participant(const Participant&) = delete;
  Participant& operator=(const Participant&) = delete;

  dds_entity_t topic(const dds::TopicConfig& topic, const dds_topic_descriptor_t* descriptor);
  dds_entity_t writer(dds_entity_t topic, const EndpointQos& qos, const std::string& what);
  // `on_data` is called from Cyclone's receive thread with `arg`.
  dds_entity_t reader(dds_entity_t topic, const EndpointQos& qos, dds_on_data_available_fn on_data, void* arg,
                      const std::string& what);
  dds_entity_t get() const noexcept { return participant_; }

 private:
  std::string name_;
  dds_entity_t participant_ = 0;
};

int matched_readers(dds_entity_t writer);
int matched_writers(dds_entity_t reader);

}  // namespace scara::cyclone

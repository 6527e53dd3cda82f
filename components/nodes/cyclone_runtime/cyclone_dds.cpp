#include "cyclone_dds.hpp"

#include <sys/stat.h>

#include <cstdlib>
#include <filesystem>
#include <set>

#include <tinyxml2.h>

namespace scara::cyclone {
namespace {

[[noreturn]] void fail_profile(const std::string& path, const std::string& profile, const std::string& rule) {
  throw CycloneError("QoS profiles '" + path + "': profile '" + profile + "': " + rule);
}

std::string text_of(const tinyxml2::XMLElement* element) {
  const char* value = element->GetText();
  std::string text = value == nullptr ? "" : value;
  const auto first = text.find_first_not_of(" \t\r\n");
  const auto last = text.find_last_not_of(" \t\r\n");
  return first == std::string::npos ? "" : text.substr(first, last - first + 1);
}

// Each child of `parent` must be named in `known`.
void only_known(const tinyxml2::XMLElement* parent, const std::set<std::string>& known, const std::string& path,
                const std::string& profile, const std::string& where) {
  for (const auto* child = parent->FirstChildElement(); child != nullptr; child = child->NextSiblingElement()) {
    if (known.count(child->Name()) == 0) {
      std::string list;
      for (const auto& name : known) list += (list.empty() ? "" : ", ") + name;
      fail_profile(path, profile,
                   "element <" + where + "/" + child->Name() + "> has no Cyclone translation (supported: " + list +
                       "); add one in components/nodes/cyclone_runtime/cyclone_dds.cpp");
    }
  }
}

const tinyxml2::XMLElement* required_child(const tinyxml2::XMLElement* parent, const char* name,
                                           const std::string& path, const std::string& profile,
                                           const std::string& where) {
  const auto* child = parent->FirstChildElement(name);
  if (child == nullptr) fail_profile(path, profile, "<" + where + "> needs a <" + name + ">");
  return child;
}

long long integer_of(const tinyxml2::XMLElement* element, const std::string& path, const std::string& profile,
                     const std::string& where, long long minimum, long long maximum) {
  const std::string text = text_of(element);
  std::size_t used = 0;
  long long value = 0;
  try {
    value = std::stoll(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used == 0 || used != text.size()) fail_profile(path, profile, "<" + where + "> must be an integer, got '" + text + "'");
  if (value < minimum || value > maximum) {
    fail_profile(path, profile, "<" + where + "> must be in " + std::to_string(minimum) + ".." +
                                    std::to_string(maximum) + ", got " + text);
  }
  return value;
}

// <topic><historyQos> of an endpoint profile.
void parse_topic(const tinyxml2::XMLElement* topic, EndpointQos& qos, const std::string& path,
                 const std::string& profile) {
  only_known(topic, {"historyQos"}, path, profile, "topic");
  if (const auto* history = topic->FirstChildElement("historyQos")) {
    only_known(history, {"kind", "depth"}, path, profile, "topic/historyQos");
    if (const auto* kind = history->FirstChildElement("kind")) {
      const std::string k = text_of(kind);
      if (k != "KEEP_LAST" && k != "KEEP_ALL") {
        fail_profile(path, profile, "<historyQos/kind> must be KEEP_LAST or KEEP_ALL, got '" + k + "'");
      }
      qos.keep_all = k == "KEEP_ALL";
    }
    if (const auto* depth = history->FirstChildElement("depth")) {
      qos.depth = static_cast<int>(integer_of(depth, path, profile, "historyQos/depth", 1, 1 << 20));
    }
  }
}

// <qos> of an endpoint profile: reliability, durability, ownership, deadline, publish mode.
void parse_qos(const tinyxml2::XMLElement* q, bool writer, EndpointQos& qos, const std::string& path,
               const std::string& profile) {
  // data_sharing: Fast DDS's own local delivery path (shared history pools); no wire effect and
  // nothing to translate: between vendors samples go over the transport anyway (docs/interop.md).
  std::set<std::string> known{"reliability", "durability", "ownership", "deadline", "data_sharing"};
  if (writer) {
    known.insert("ownershipStrength");
    known.insert("publishMode");  // Fast DDS's sender-thread choice; no wire effect (docs/interop.md)
  }
  only_known(q, known, path, profile, "qos");
  if (const auto* reliability = q->FirstChildElement("reliability")) {
    only_known(reliability, {"kind"}, path, profile, "qos/reliability");
    const std::string k = text_of(required_child(reliability, "kind", path, profile, "qos/reliability"));
    if (k != "RELIABLE" && k != "BEST_EFFORT") {
      fail_profile(path, profile, "<reliability/kind> must be RELIABLE or BEST_EFFORT, got '" + k + "'");
    }
    qos.reliable = k == "RELIABLE";
  }
  if (const auto* durability = q->FirstChildElement("durability")) {
    only_known(durability, {"kind"}, path, profile, "qos/durability");
    const std::string k = text_of(required_child(durability, "kind", path, profile, "qos/durability"));
    if (k != "VOLATILE" && k != "TRANSIENT_LOCAL") {
      fail_profile(path, profile,
                   "<durability/kind> must be VOLATILE or TRANSIENT_LOCAL (TRANSIENT/PERSISTENT need a durability "
                   "service Cyclone 0.10 does not have), got '" + k + "'");
    }
    qos.transient_local = k == "TRANSIENT_LOCAL";
  }
  if (const auto* ownership = q->FirstChildElement("ownership")) {
    only_known(ownership, {"kind"}, path, profile, "qos/ownership");
    const std::string k = text_of(required_child(ownership, "kind", path, profile, "qos/ownership"));
    if (k != "SHARED" && k != "EXCLUSIVE") {
      fail_profile(path, profile, "<ownership/kind> must be SHARED or EXCLUSIVE, got '" + k + "'");
    }
    qos.exclusive = k == "EXCLUSIVE";
  }
  if (const auto* strength = q->FirstChildElement("ownershipStrength")) {
    only_known(strength, {"value"}, path, profile, "qos/ownershipStrength");
    qos.strength = static_cast<int>(
        integer_of(required_child(strength, "value", path, profile, "qos/ownershipStrength"), path, profile,
                   "ownershipStrength/value", 0, 2147483647LL));
  }
  if (const auto* deadline = q->FirstChildElement("deadline")) {
    only_known(deadline, {"period"}, path, profile, "qos/deadline");
    const auto* period = required_child(deadline, "period", path, profile, "qos/deadline");
    only_known(period, {"sec", "nanosec"}, path, profile, "qos/deadline/period");
    long long ns = 0;
    if (const auto* sec = period->FirstChildElement("sec")) {
      ns += integer_of(sec, path, profile, "deadline/period/sec", 0, 1LL << 31) * 1'000'000'000LL;
    }
    if (const auto* nsec = period->FirstChildElement("nanosec")) {
      ns += integer_of(nsec, path, profile, "deadline/period/nanosec", 0, 999'999'999LL);
    }
    qos.deadline_ns = ns;
  }
  if (const auto* mode = q->FirstChildElement("publishMode")) {
    only_known(mode, {"kind"}, path, profile, "qos/publishMode");
    const std::string k = text_of(required_child(mode, "kind", path, profile, "qos/publishMode"));
    if (k != "SYNCHRONOUS" && k != "ASYNCHRONOUS") {
      fail_profile(path, profile, "<publishMode/kind> must be SYNCHRONOUS or ASYNCHRONOUS, got '" + k + "'");
    }
  }
}

EndpointQos parse_endpoint(const tinyxml2::XMLElement* element, bool writer, const std::string& path,
                           const std::string& profile) {
  EndpointQos qos;
  qos.reliable = writer;  // Fast DDS 2.9 defaults: writers RELIABLE, readers BEST_EFFORT
  // <times>: RTPS protocol timing (heartbeat, ack-nack delays) of Fast DDS's reliability engine.
  // It is no DDS QoS, is not sent in discovery and does not affect matching; Cyclone sets its own
  // in the config file (Internal/HeartbeatInterval). Accepted and not translated (docs/interop.md).
  // <historyMemoryPolicy>: how Fast DDS allocates its own history (PREALLOCATED...); local only.
  only_known(element, {"topic", "qos", "times", "historyMemoryPolicy"}, path, profile, element->Name());
  if (const auto* memory = element->FirstChildElement("historyMemoryPolicy")) {
    const std::string k = text_of(memory);
    if (k != "PREALLOCATED" && k != "PREALLOCATED_WITH_REALLOC" && k != "DYNAMIC" && k != "DYNAMIC_REUSABLE") {
      fail_profile(path, profile,
                   "<historyMemoryPolicy> must be PREALLOCATED, PREALLOCATED_WITH_REALLOC, DYNAMIC or "
                   "DYNAMIC_REUSABLE, got '" + k + "'");
    }
  }
  if (const auto* topic = element->FirstChildElement("topic")) parse_topic(topic, qos, path, profile);
  if (const auto* q = element->FirstChildElement("qos")) parse_qos(q, writer, qos, path, profile);
  return qos;
}

}  // namespace

std::string require_cyclone_config() {
  const char* value = std::getenv(kConfigEnvironment);
  if (value == nullptr || *value == '\0') {
    throw CycloneError(std::string(kConfigEnvironment) +
                       " is not set: it must name the Cyclone config file (deploy/dds/cyclonedds.xml); refusing "
                       "to create a participant with Cyclone's builtin defaults (multicast on every interface)");
  }
  std::string path = value;
  if (path.find('<') != std::string::npos || path.find(',') != std::string::npos) {
    throw CycloneError(std::string(kConfigEnvironment) + "='" + path +
                       "': must name one config file (deploy/dds/cyclonedds.xml), not inline XML or a list");
  }
  if (path.rfind("file://", 0) == 0) path = path.substr(7);
  struct stat info{};
  if (::stat(path.c_str(), &info) != 0 || !S_ISREG(info.st_mode)) {
    throw CycloneError(std::string(kConfigEnvironment) + "='" + value + "': no such file");
  }
  return path;
}

QosProfiles::QosProfiles(const std::string& xml_path) : path_(xml_path) {
  tinyxml2::XMLDocument document;
  if (document.LoadFile(xml_path.c_str()) != tinyxml2::XML_SUCCESS) {
    throw CycloneError("QoS profiles '" + xml_path + "': cannot be read or is not valid XML (" +
                       (document.ErrorStr() == nullptr ? std::string("unknown error") : document.ErrorStr()) + ")");
  }
  const auto* root = document.RootElement();
  const tinyxml2::XMLElement* profiles = nullptr;
  if (root != nullptr && std::string(root->Name()) == "profiles") profiles = root;
  if (root != nullptr && std::string(root->Name()) == "dds") profiles = root->FirstChildElement("profiles");
  if (profiles == nullptr) throw CycloneError("QoS profiles '" + xml_path + "': no <profiles> element");
  for (const auto* e = profiles->FirstChildElement(); e != nullptr; e = e->NextSiblingElement()) {
    const std::string kind = e->Name();
    if (kind != "data_writer" && kind != "data_reader") continue;
    const char* name = e->Attribute("profile_name");
    if (name == nullptr || *name == '\0') {
      throw CycloneError("QoS profiles '" + xml_path + "': a <" + kind + "> has no profile_name");
    }
    auto& table = kind == "data_writer" ? writers_ : readers_;
    table[name] = parse_endpoint(e, kind == "data_writer", xml_path, name);
  }
}

const EndpointQos& QosProfiles::writer(const std::string& profile) const {
  const auto it = writers_.find(profile);
  if (it == writers_.end()) {
    throw CycloneError("QoS profiles '" + path_ + "': no <data_writer profile_name=\"" + profile +
                       "\"> (named in the topics config)");
  }
  return it->second;
}

const EndpointQos& QosProfiles::reader(const std::string& profile) const {
  const auto it = readers_.find(profile);
  if (it == readers_.end()) {
    throw CycloneError("QoS profiles '" + path_ + "': no <data_reader profile_name=\"" + profile +
                       "\"> (named in the topics config)");
  }
  return it->second;
}

QosPtr QosProfiles::to_cyclone(const EndpointQos& qos, bool writer) {
  QosPtr result(dds_create_qos(), dds_delete_qos);
  dds_qset_reliability(result.get(), qos.reliable ? DDS_RELIABILITY_RELIABLE : DDS_RELIABILITY_BEST_EFFORT,
                       DDS_MSECS(100));
  dds_qset_durability(result.get(), qos.transient_local ? DDS_DURABILITY_TRANSIENT_LOCAL : DDS_DURABILITY_VOLATILE);
  dds_qset_history(result.get(), qos.keep_all ? DDS_HISTORY_KEEP_ALL : DDS_HISTORY_KEEP_LAST, qos.depth);
  dds_qset_ownership(result.get(), qos.exclusive ? DDS_OWNERSHIP_EXCLUSIVE : DDS_OWNERSHIP_SHARED);
  if (writer) dds_qset_ownership_strength(result.get(), qos.strength.value_or(0));
  if (qos.deadline_ns) dds_qset_deadline(result.get(), *qos.deadline_ns);
  // XCDR1: what Fast DDS 2.9 writes and expects for @final types (docs/interop.md).
  const dds_data_representation_id_t xcdr1[] = {DDS_DATA_REPRESENTATION_XCDR1};
  dds_qset_data_representation(result.get(), 1, xcdr1);
  return result;
}

std::string default_profiles_path(const std::string& dds_config_path) {
  return (std::filesystem::path(dds_config_path).parent_path() / "fastdds_profiles.xml").string();
}

Participant::Participant(int domain, std::string name) : name_(std::move(name)) {
  require_cyclone_config();
  participant_ = dds_create_participant(static_cast<dds_domainid_t>(domain), nullptr, nullptr);
  if (participant_ < 0) {
    throw CycloneError(name_ + ": cannot create a Cyclone participant on domain " + std::to_string(domain) + " (" +
                       dds_strretcode(participant_) + "; check the config CYCLONEDDS_URI names)");
  }
}

Participant::~Participant() {
  if (participant_ > 0) dds_delete(participant_);
}

dds_entity_t Participant::topic(const dds::TopicConfig& topic, const dds_topic_descriptor_t* descriptor) {
  const dds_entity_t result = dds_create_topic(participant_, descriptor, topic.name.c_str(), nullptr, nullptr);
  if (result < 0) {
    throw CycloneError(name_ + ": cannot create topic '" + topic.name + "' (" + dds_strretcode(result) + ")");
  }
  return result;
}

dds_entity_t Participant::writer(dds_entity_t topic, const EndpointQos& qos, const std::string& what) {
  const QosPtr q = QosProfiles::to_cyclone(qos, true);
  const dds_entity_t result = dds_create_writer(participant_, topic, q.get(), nullptr);
  if (result < 0) throw CycloneError(name_ + ": cannot create the " + what + " writer (" + dds_strretcode(result) + ")");
  return result;
}

dds_entity_t Participant::reader(dds_entity_t topic, const EndpointQos& qos, dds_on_data_available_fn on_data,
                                 void* arg, const std::string& what) {
  const QosPtr q = QosProfiles::to_cyclone(qos, false);
  dds_listener_t* listener = dds_create_listener(arg);
  dds_lset_data_available(listener, on_data);
  const dds_entity_t result = dds_create_reader(participant_, topic, q.get(), listener);
  dds_delete_listener(listener);
  if (result < 0) throw CycloneError(name_ + ": cannot create the " + what + " reader (" + dds_strretcode(result) + ")");
  return result;
}

int matched_readers(dds_entity_t writer) {
  dds_publication_matched_status_t status{};
  if (dds_get_publication_matched_status(writer, &status) < 0) return 0;
  return static_cast<int>(status.current_count);
}

int matched_writers(dds_entity_t reader) {
  dds_subscription_matched_status_t status{};
  if (dds_get_subscription_matched_status(reader, &status) < 0) return 0;
  return static_cast<int>(status.current_count);
}

}  // namespace scara::cyclone

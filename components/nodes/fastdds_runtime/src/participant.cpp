#include "scara/dds/participant.hpp"

#include <sys/stat.h>

#include <chrono>
#include <iostream>
#include <memory>
#include <cstdlib>
#include <thread>

#include <fastdds/dds/core/status/PublicationMatchedStatus.hpp>
#include <fastdds/dds/core/status/SubscriptionMatchedStatus.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/log/Log.hpp>
#include <fastdds/dds/log/OStreamConsumer.hpp>
#include <fastrtps/rtps/attributes/PropertyPolicy.h>

#include <spdlog/spdlog.h>

#include "scara/dds/clock.hpp"
#include "scara/dds/realtime.hpp"
#include "scara/dds/sender_threads.hpp"
#include "scara/dds/signals.hpp"

namespace scara::dds {

using namespace eprosima::fastdds::dds;

namespace {

// Fast DDS reports why a peer's certificate or permissions were refused (expired, unknown CA, bad
// signature, ...) only as a SECURITY *warning*, and its default verbosity is Error. A secure
// participant therefore logs warnings too, but only those of the security categories, less the
// benign "No key material yet" (key exchange still under way at start-up, hundreds per run);
// everything else stays at Error as before (docs/security.md).
class SecurityLogConsumer : public OStreamConsumer {
 public:
  void Consume(const Log::Entry& entry) override {
    const char* category = entry.context.category != nullptr ? entry.context.category : "";
    if (entry.kind == Log::Kind::Error ||
        (std::string(category).rfind("SECURITY", 0) == 0 && entry.message.rfind("No key material yet", 0) != 0)) {
      OStreamConsumer::Consume(entry);
    }
  }

 protected:
  std::ostream& get_stream(const Log::Entry&) override { return std::cout; }
};

// Says where the participant's sender threads run (scara/dds/sender_threads.hpp): the log line is
// the evidence that a real-time node cannot be starved by one of them.
void report_sender_threads(const std::string& name) {
  const int priority = realtime_priority_of_this_thread();
  if (demoted_sender_threads() > 0) {
    spdlog::info("{}: {} Fast DDS sender thread(s) at SCHED_FIFO {}, one below the node's other threads (docs/dds.md)",
                 name, demoted_sender_threads(), sender_thread_priority(priority));
  } else if (priority > 0) {
    spdlog::warn("{}: real-time, but none of the {} Fast DDS sender thread(s) seen was moved below the loop; a "
                 "spinning sender can starve this CPU (docs/dds.md \"Sender threads below the loop\")",
                 name, seen_sender_threads());
  }
}

bool profile_is_secure(DomainParticipantFactory* factory, const std::string& profile) {
  DomainParticipantQos qos;
  if (factory->get_participant_qos_from_profile(profile, qos) != ReturnCode_t::RETCODE_OK) return false;
  return eprosima::fastrtps::rtps::PropertyPolicyHelper::find_property(qos.properties(), "dds.sec.auth.plugin") !=
         nullptr;
}

}  // namespace

std::string require_profiles_file() {
  const char* value = std::getenv(kProfilesEnvironment);
  if (value == nullptr || *value == '\0') {
    throw DdsError(std::string(kProfilesEnvironment) +
                   " is not set: it must name the XML profiles file (deploy/dds/fastdds_profiles.xml); "
                   "refusing to create a participant with Fast DDS's builtin (multicast) defaults");
  }
  struct stat info{};
  if (::stat(value, &info) != 0 || !S_ISREG(info.st_mode)) {
    throw DdsError(std::string(kProfilesEnvironment) + "='" + value + "': no such file");
  }
  return value;
}

Participant::Participant(const DdsConfig& config, int domain, std::string name)
    : name_(std::move(name)), domain_(domain) {
  const std::string profiles = require_profiles_file();
  auto* factory = DomainParticipantFactory::get_instance();
  if (factory->load_XML_profiles_file(profiles) != ReturnCode_t::RETCODE_OK) {
    throw DdsError(name_ + ": cannot load the DDS profiles file '" + profiles + "' (XML error, see log)");
  }
  const bool secure = profile_is_secure(factory, config.participant_profile);
  if (secure) {
    Log::ClearConsumers();
    Log::RegisterConsumer(std::make_unique<SecurityLogConsumer>());
    Log::SetVerbosity(Log::Kind::Warning);
  }
  participant_ = factory->create_participant_with_profile(static_cast<DomainId_t>(domain), config.participant_profile);
  if (participant_ == nullptr) {
    Log::Flush();
    throw DdsError(name_ + ": cannot create a participant on domain " + std::to_string(domain) + " from profile '" +
                   config.participant_profile + "' of '" + profiles + "'" +
                   (secure ? " (DDS Security: the reason is the SECURITY line above)" : ""));
  }
  report_sender_threads(name_);
  publisher_ = participant_->create_publisher(PUBLISHER_QOS_DEFAULT);
  subscriber_ = participant_->create_subscriber(SUBSCRIBER_QOS_DEFAULT);
  if (publisher_ == nullptr || subscriber_ == nullptr) {
    factory->delete_participant(participant_);
    throw DdsError(name_ + ": cannot create the publisher/subscriber");
  }
}

Participant::~Participant() {
  if (participant_ == nullptr) return;
  participant_->delete_contained_entities();
  DomainParticipantFactory::get_instance()->delete_participant(participant_);
}

Topic* Participant::topic(const TopicConfig& config, TypeSupport type) {
  if (participant_->find_type(type.get_type_name()).empty() &&
      type.register_type(participant_) != ReturnCode_t::RETCODE_OK) {
    throw DdsError(name_ + ": cannot register type '" + type.get_type_name() + "'");
  }
  Topic* result = participant_->create_topic(config.name, type.get_type_name(), TOPIC_QOS_DEFAULT);
  if (result == nullptr) throw DdsError(name_ + ": cannot create topic '" + config.name + "'");
  return result;
}

DataWriter* Participant::writer(Topic* topic, const std::string& profile, DataWriterListener* listener) {
  DataWriter* result = publisher_->create_datawriter_with_profile(topic, profile, listener);
  if (result == nullptr) {
    throw DdsError(name_ + ": cannot create a writer on '" + topic->get_name() + "' with profile '" + profile +
                   "' (profile missing from the XML?)");
  }
  return result;
}

int Participant::writer_history_depth(const std::string& profile) const {
  DataWriterQos qos;
  if (publisher_->get_datawriter_qos_from_profile(profile, qos) != ReturnCode_t::RETCODE_OK) return -1;
  return qos.history().kind == KEEP_LAST_HISTORY_QOS ? qos.history().depth : -1;
}

DataReader* Participant::reader(Topic* topic, const std::string& profile, DataReaderListener* listener) {
  DataReader* result = subscriber_->create_datareader_with_profile(topic, profile, listener);
  if (result == nullptr) {
    throw DdsError(name_ + ": cannot create a reader on '" + topic->get_name() + "' with profile '" + profile +
                   "' (profile missing from the XML?)");
  }
  return result;
}

int matched_readers(DataWriter* writer) {
  PublicationMatchedStatus status;
  writer->get_publication_matched_status(status);
  return status.current_count;
}

int readers_ever_matched(DataWriter* writer) {
  PublicationMatchedStatus status;
  writer->get_publication_matched_status(status);
  return status.total_count;
}

int matched_writers(DataReader* reader) {
  SubscriptionMatchedStatus status;
  reader->get_subscription_matched_status(status);
  return status.current_count;
}

}  // namespace scara::dds

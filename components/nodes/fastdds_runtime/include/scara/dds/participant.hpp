#pragma once
// A DomainParticipant created from the XML profile named in deploy/dds/topics.yaml, never from
// the builtin default QoS (which multicasts discovery off-host). Fast-DDS-examples style: the
// constructor creates everything and throws DdsError naming what failed; the destructor deletes
// every entity it created.

#include <cstdint>
#include <functional>
#include <stdexcept>
#include <string>

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/DataWriterListener.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>

#include "scara/dds/config.hpp"
#include "scara/dds/signals.hpp"  // wait_until

namespace scara::dds {

class DdsError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

inline constexpr const char* kProfilesEnvironment = "FASTRTPS_DEFAULT_PROFILES_FILE";

// Returns the profiles file named by FASTRTPS_DEFAULT_PROFILES_FILE; throws DdsError when the
// variable is unset or the file does not exist (a participant must never fall back to defaults).
std::string require_profiles_file();

class Participant {
 public:
  // Loads the XML profiles, creates the participant from config.participant_profile on `domain`,
  // one publisher and one subscriber. `name` names the node in errors.
  Participant(const DdsConfig& config, int domain, std::string name);
  ~Participant();
  Participant(const Participant&) = delete;
  Participant& operator=(const Participant&) = delete;

  // Registers `type` (once per type name) and creates the topic.
  eprosima::fastdds::dds::Topic* topic(const TopicConfig& topic, eprosima::fastdds::dds::TypeSupport type);
  eprosima::fastdds::dds::DataWriter* writer(eprosima::fastdds::dds::Topic* topic, const std::string& profile,
                                             eprosima::fastdds::dds::DataWriterListener* listener = nullptr);
  eprosima::fastdds::dds::DataReader* reader(eprosima::fastdds::dds::Topic* topic, const std::string& profile,
                                             eprosima::fastdds::dds::DataReaderListener* listener);

  // The KEEP_LAST depth of a writer profile in the loaded XML, or -1 when it has none.
  int writer_history_depth(const std::string& profile) const;

  eprosima::fastdds::dds::DomainParticipant* get() const noexcept { return participant_; }
  int domain() const noexcept { return domain_; }

 private:
  std::string name_;
  int domain_;
  eprosima::fastdds::dds::DomainParticipant* participant_ = nullptr;
  eprosima::fastdds::dds::Publisher* publisher_ = nullptr;
  eprosima::fastdds::dds::Subscriber* subscriber_ = nullptr;
};

// Matched counts (what the discovery handshake has established so far).
int matched_readers(eprosima::fastdds::dds::DataWriter* writer);
int matched_writers(eprosima::fastdds::dds::DataReader* reader);
// Readers this writer ever matched, those gone since included (the status's total_count).
int readers_ever_matched(eprosima::fastdds::dds::DataWriter* writer);

}  // namespace scara::dds

// Interop configuration: the QoS the Cyclone side derives from the project's Fast DDS profiles,
// the loopback-only Cyclone config, and the refusals on bad input. No participant is created here
// except by the executables, which must refuse before creating one.
#include <gtest/gtest.h>

#include <csignal>
#include <fstream>

#include "cyclone_dds.hpp"
#include "interop_harness.hpp"
#include "scara/dds/config.hpp"

namespace scara::interop_test {
namespace {

std::string write_profiles(const std::string& dir, const std::string& body) {
  const std::string path = dir + "/profiles.xml";
  std::ofstream(path) << "<?xml version=\"1.0\"?>\n<dds><profiles>" << body << "</profiles></dds>\n";
  return path;
}

std::string error_of(const std::string& path) {
  try {
    cyclone::QosProfiles profiles(path);
  } catch (const cyclone::CycloneError& error) {
    return error.what();
  }
  return "";
}

// Writer offers and reader requests are compatible (DDS RxO rules) for every loop topic, in the
// translation both vendors see.
void expect_compatible(const cyclone::EndpointQos& writer, const cyclone::EndpointQos& reader, const std::string& what) {
  EXPECT_TRUE(writer.reliable || !reader.reliable) << what << ": reader RELIABLE, writer BEST_EFFORT";
  EXPECT_TRUE(writer.transient_local || !reader.transient_local) << what << ": reader TRANSIENT_LOCAL, writer VOLATILE";
  EXPECT_EQ(writer.exclusive, reader.exclusive) << what << ": ownership kinds differ";
}

TEST(InteropConfig, ProjectProfilesTranslateAndMatch) {
  const dds::DdsConfig config = dds::load_dds_config(kTopics);
  const cyclone::QosProfiles profiles(cyclone::default_profiles_path(kTopics));
  EXPECT_EQ(profiles.path(), kProfiles);
  for (const dds::TopicConfig* topic :
       {&config.state, &config.reference, &config.command, &config.controller_status, &config.metrics}) {
    const cyclone::EndpointQos& writer = profiles.writer(topic->writer_profile);
    expect_compatible(writer, profiles.reader(topic->reader_profile), topic->name);
    if (topic != &config.controller_status && topic != &config.metrics) {
      expect_compatible(writer, profiles.reader(config.monitor_reader_profile), topic->name + " (monitor reader)");
    }
  }
  // The loop topics are RELIABLE + TRANSIENT_LOCAL KEEP_LAST, as the profile says.
  const cyclone::EndpointQos& command = profiles.writer(config.command.writer_profile);
  EXPECT_TRUE(command.reliable);
  EXPECT_TRUE(command.transient_local);
  EXPECT_FALSE(command.keep_all);
  EXPECT_GE(command.depth, 1);
}

TEST(InteropConfig, CycloneQosIsXcdr1AndCarriesTheProfile) {
  cyclone::EndpointQos qos;
  qos.reliable = true;
  qos.transient_local = true;
  qos.depth = 7;
  qos.exclusive = true;
  qos.strength = 42;
  const cyclone::QosPtr q = cyclone::QosProfiles::to_cyclone(qos, true);
  uint32_t n = 0;
  dds_data_representation_id_t* values = nullptr;
  ASSERT_TRUE(dds_qget_data_representation(q.get(), &n, &values));
  ASSERT_EQ(n, 1U);
  EXPECT_EQ(values[0], DDS_DATA_REPRESENTATION_XCDR1);
  dds_free(values);
  dds_reliability_kind_t reliability{};
  dds_duration_t blocking = 0;
  ASSERT_TRUE(dds_qget_reliability(q.get(), &reliability, &blocking));
  EXPECT_EQ(reliability, DDS_RELIABILITY_RELIABLE);
  dds_history_kind_t history{};
  int32_t depth = 0;
  ASSERT_TRUE(dds_qget_history(q.get(), &history, &depth));
  EXPECT_EQ(history, DDS_HISTORY_KEEP_LAST);
  EXPECT_EQ(depth, 7);
  dds_ownership_kind_t ownership{};
  ASSERT_TRUE(dds_qget_ownership(q.get(), &ownership));
  EXPECT_EQ(ownership, DDS_OWNERSHIP_EXCLUSIVE);
  int32_t strength = 0;
  ASSERT_TRUE(dds_qget_ownership_strength(q.get(), &strength));
  EXPECT_EQ(strength, 42);
}

TEST(InteropConfig, ProfileDefaultsAreFastDdsDefaults) {
  const std::string dir = fresh_dir("config-defaults");
  const cyclone::QosProfiles profiles(write_profiles(
      dir, "<data_writer profile_name=\"w\"/><data_reader profile_name=\"r\"/>"
           "<data_writer profile_name=\"x\"><qos><ownership><kind>EXCLUSIVE</kind></ownership>"
           "<ownershipStrength><value>5</value></ownershipStrength><publishMode><kind>SYNCHRONOUS</kind>"
           "</publishMode></qos><times><heartbeatPeriod><sec>0</sec><nanosec>20000000</nanosec></heartbeatPeriod>"
           "</times></data_writer>"));
  EXPECT_TRUE(profiles.writer("w").reliable);   // Fast DDS writers default to RELIABLE
  EXPECT_FALSE(profiles.reader("r").reliable);  // readers to BEST_EFFORT
  EXPECT_FALSE(profiles.writer("w").transient_local);
  EXPECT_EQ(profiles.writer("w").depth, 1);
  EXPECT_TRUE(profiles.writer("x").exclusive);
  EXPECT_EQ(profiles.writer("x").strength.value_or(-1), 5);
}

TEST(InteropConfig, UntranslatableProfileIsAnErrorNamingFileProfileAndElement) {
  const std::string dir = fresh_dir("config-errors");
  std::string error = error_of(write_profiles(
      dir, "<data_writer profile_name=\"cmd\"><qos><liveliness><kind>MANUAL_BY_TOPIC</kind></liveliness></qos>"
           "</data_writer>"));
  EXPECT_NE(error.find(dir + "/profiles.xml"), std::string::npos) << error;
  EXPECT_NE(error.find("'cmd'"), std::string::npos) << error;
  EXPECT_NE(error.find("qos/liveliness"), std::string::npos) << error;
  EXPECT_NE(error.find("no Cyclone translation"), std::string::npos) << error;

  error = error_of(write_profiles(
      dir, "<data_reader profile_name=\"r\"><qos><durability><kind>PERSISTENT</kind></durability></qos>"
           "</data_reader>"));
  EXPECT_NE(error.find("durability/kind"), std::string::npos) << error;
  EXPECT_NE(error.find("PERSISTENT"), std::string::npos) << error;

  error = error_of(write_profiles(
      dir, "<data_reader profile_name=\"r\"><topic><historyQos><depth>-3</depth></historyQos></topic></data_reader>"));
  EXPECT_NE(error.find("historyQos/depth"), std::string::npos) << error;

  error = error_of(dir + "/missing.xml");
  EXPECT_NE(error.find("missing.xml"), std::string::npos) << error;

  const cyclone::QosProfiles empty(write_profiles(dir, ""));
  try {
    empty.writer("command_writer");
    ADD_FAILURE() << "a missing profile must throw";
  } catch (const cyclone::CycloneError& e) {
    EXPECT_NE(std::string(e.what()).find("command_writer"), std::string::npos) << e.what();
  }
}

TEST(InteropConfig, ShippedCycloneConfigIsLoopbackOnly) {
  const std::string text = read_file(kCycloneConfig);
  EXPECT_NE(text.find("<NetworkInterface address=\"127.0.0.1\"/>"), std::string::npos);
  EXPECT_NE(text.find("<AllowMulticast>false</AllowMulticast>"), std::string::npos);
  EXPECT_NE(text.find("<Peer address=\"127.0.0.1\"/>"), std::string::npos);
  EXPECT_NE(text.find("<ParticipantIndex>auto</ParticipantIndex>"), std::string::npos);
  EXPECT_NE(text.find("<MaxAutoParticipantIndex>50</MaxAutoParticipantIndex>"), std::string::npos);
}

// Without CYCLONEDDS_URI (or with anything but a config file) both executables refuse to start,
// before creating a participant, with an error naming the variable.
TEST(InteropConfig, ExecutablesRefuseToStartWithoutTheCycloneConfig) {
  const std::string dir = fresh_dir("config-refuse");
  struct Case {
    std::optional<std::string> uri;  // nullopt: unset
    std::string expect;
  };
  const std::vector<Case> cases = {
      {std::nullopt, "CYCLONEDDS_URI is not set"},
      {"", "CYCLONEDDS_URI is not set"},
      {"<CycloneDDS/>", "not inline XML"},
      {"file:///nonexistent/cyclonedds.xml", "no such file"},
  };
  int i = 0;
  for (const Case& c : cases) {
    for (const std::string& exe : {cyclone("controller"), cyclone("observer")}) {
      std::vector<std::string> argv{exe, "--domain", "205", "--dds-config", kTopics};
      if (exe == cyclone("controller")) argv.insert(argv.end(), {"--scenario", kScenario});
      const std::string log = dir + "/run" + std::to_string(i++) + ".log";
      Child child(with_cyclone_uri(c.uri, argv), log);
      EXPECT_EQ(child.wait(30.0), 2) << exe << ": " << read_file(log);
      const std::string text = read_file(log);
      EXPECT_NE(text.find(c.expect), std::string::npos) << exe << ": " << text;
      EXPECT_EQ(text.find("ready"), std::string::npos) << exe << ": " << text;
    }
  }
}

// The Cyclone half of an EXCLUSIVE-ownership swap (issue 4 has not switched the command topic to
// EXCLUSIVE yet, so no Fast DDS node can take part): with a test copy of the profiles whose command
// endpoints are EXCLUSIVE, a standby starts at its --ownership-strength and SIGUSR1 raises it to
// --promoted-strength through dds_set_qos. Only Cyclone runs here (shipped loopback config).
TEST(InteropConfig, ExclusiveOwnershipStandbyRaisesItsStrengthWhenPromoted) {
  use_cyclone_loopback_config();
  const std::string dir = fresh_dir("config-exclusive");
  std::string text = read_file(kProfiles);
  for (std::size_t at = text.find("<kind>SHARED</kind>"); at != std::string::npos;
       at = text.find("<kind>SHARED</kind>", at)) {
    text.replace(at, 19, "<kind>EXCLUSIVE</kind>");
  }
  const std::string profiles = dir + "/exclusive_profiles.xml";
  std::ofstream(profiles) << text;
  const std::string log = dir + "/controller.log";
  Child standby({cyclone("controller"), "--scenario", kScenario, "--dds-config", kTopics, "--qos-profiles", profiles,
                 "--domain", "206", "--expect-command-readers", "0", "--role", "standby", "--ownership-strength", "5",
                 "--promoted-strength", "50", "--summary", dir + "/summary.json"},
                log);
  ASSERT_TRUE(wait_for_text(log, "ready (standby)", 30.0)) << read_file(log);
  EXPECT_NE(read_file(log).find("EXCLUSIVE ownership"), std::string::npos) << read_file(log);
  standby.signal_group(SIGUSR1);
  ASSERT_TRUE(wait_for_text(log, "promoted:", 10.0)) << read_file(log);
  EXPECT_EQ(standby.stop(), 0) << read_file(log);
  EXPECT_NE(read_file(log).find("command writer strength raised to 50"), std::string::npos) << read_file(log);
  const nlohmann::json summary = read_json(dir + "/summary.json");
  EXPECT_EQ(summary["ownership"], "EXCLUSIVE");
  EXPECT_EQ(summary["ownership_strength"], 50);
  EXPECT_TRUE(summary["promoted"].get<bool>());
}

}  // namespace
}  // namespace scara::interop_test

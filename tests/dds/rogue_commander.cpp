// scara_rogue_commander (tests only): answers every JointState with bad TorqueCommands —
//   a non-finite torque from an accepted controller id, a finite torque from an unknown id, and a
//   large finite torque for the previous (old) state from an accepted id.
// The plant must reject and count all three kinds and apply none of them.
// --flood N repeats the set N times per state; --out-of-range X adds, per repetition, a finite
// torque X (far above loop.command_torque_bound) for the open state from the accepted id and from
// the unknown id, and a +inf torque: the fault campaign (tests/fault) floods with these.
#include <cmath>
#include <cstdint>
#include <limits>
#include <memory>
#include <string>

#include <CLI/CLI.hpp>
#include <fastdds/dds/core/status/PublicationMatchedStatus.hpp>
#include <fastdds/dds/core/status/SubscriptionMatchedStatus.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <spdlog/spdlog.h>

#include "scara/dds/clock.hpp"
#include "scara/dds/config.hpp"
#include "scara/dds/participant.hpp"
#include "scara/dds/signals.hpp"
#include "scara_msgsPubSubTypes.h"

using namespace eprosima::fastdds::dds;

namespace {

class Rogue : public DataReaderListener {
 public:
  Rogue(const scara::dds::DdsConfig& config, int domain, std::int32_t valid_id, std::int32_t unknown_id, int flood = 1,
        double out_of_range = 0.0)
      : valid_id_(valid_id), unknown_id_(unknown_id), flood_(flood), out_of_range_(out_of_range) {
    participant_ = std::make_unique<scara::dds::Participant>(config, domain, "scara_rogue_commander");
    Topic* state = participant_->topic(config.state, TypeSupport(new scara::msg::JointStatePubSubType()));
    Topic* command = participant_->topic(config.command, TypeSupport(new scara::msg::TorqueCommandPubSubType()));
    writer_ = participant_->writer(command, config.command.writer_profile);
    reader_ = participant_->reader(state, config.state.reader_profile, this);
  }
  ~Rogue() override { participant_.reset(); }

  void on_data_available(DataReader* reader) override {
    SampleInfo info;
    while (reader->take_next_sample(&state_, &info) == ReturnCode_t::RETCODE_OK) {
      if (!info.valid_data) continue;
      const std::uint64_t k = state_.seq();
      for (int i = 0; i < flood_; ++i) {
        if (out_of_range_ != 0.0) send(valid_id_, k, out_of_range_);  // first: ahead of the real answer
        send(valid_id_, k, std::numeric_limits<double>::quiet_NaN());
        send(unknown_id_, k, 1000.0);
        if (k > 0) send(valid_id_, k - 1, 1000.0);
        if (out_of_range_ != 0.0) {
          send(unknown_id_, k, -out_of_range_);
          send(valid_id_, k, std::numeric_limits<double>::infinity());
        }
      }
      ++answered_;
    }
  }
  std::uint64_t answered() const { return answered_; }
  // How many readers of its commands / writers of the state it ever matched (tests/security).
  int command_readers_ever_matched() const {
    PublicationMatchedStatus status;
    writer_->get_publication_matched_status(status);
    return status.total_count;
  }
  int state_writers_ever_matched() const {
    SubscriptionMatchedStatus status;
    reader_->get_subscription_matched_status(status);
    return status.total_count;
  }

 private:
  void send(std::int32_t id, std::uint64_t state_seq, double torque) {
    command_.seq(sent_++);
    command_.sim_time_s(state_.sim_time_s());
    command_.send_time_ns(scara::dds::monotonic_ns());
    command_.state_seq(state_seq);
    command_.state_send_time_ns(state_.send_time_ns());
    command_.controller_id(id);
    for (int j = 0; j < 4; ++j) command_.torque()[j] = torque;
    command_.adaptive_weight_norm(0.0);
    command_.compute_time_ns(-1);  // not measured (the IDL's -1)
    writer_->write(&command_);
  }

  std::int32_t valid_id_, unknown_id_;
  int flood_;
  double out_of_range_;
  std::unique_ptr<scara::dds::Participant> participant_;
  DataWriter* writer_ = nullptr;
  DataReader* reader_ = nullptr;
  scara::msg::JointState state_;
  scara::msg::TorqueCommand command_;
  std::uint64_t sent_ = 0, answered_ = 0;
};

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Publishes invalid torque commands (tests only)"};
  std::string dds_config = "deploy/dds/topics.yaml";
  int domain = -1;
  std::int32_t valid_id = 1, unknown_id = 99;
  app.add_option("--dds-config", dds_config)->check(CLI::ExistingFile);
  app.add_option("--domain", domain)->check(CLI::Range(0, 232));
  app.add_option("--valid-id", valid_id, "an id the plant accepts (used with bad torques / old sequences)");
  app.add_option("--unknown-id", unknown_id, "an id the plant does not accept");
  int flood = 1;
  double out_of_range = 0.0;
  app.add_option("--flood", flood, "send the set of bad commands this many times per state")->check(CLI::Range(1, 1000));
  app.add_option("--out-of-range", out_of_range, "also send this finite torque (0: off) for the open state");
  CLI11_PARSE(app, argc, argv);
  scara::dds::install_stop_signals();
  try {
    const auto config = scara::dds::load_dds_config(dds_config);
    Rogue rogue(config, scara::dds::resolve_domain(domain, config), valid_id, unknown_id, flood, out_of_range);
    spdlog::info("scara_rogue_commander: ready");
    scara::dds::wait_for_stop();
    spdlog::info("scara_rogue_commander: answered {} states with bad commands", rogue.answered());
    spdlog::info("scara_rogue_commander: matched {} command readers and {} state writers in total",
                 rogue.command_readers_ever_matched(), rogue.state_writers_ever_matched());
    return 0;
  } catch (const std::exception& error) {
    spdlog::error("scara_rogue_commander: {}", error.what());
    return 2;
  }
}

// scara_bench_pingpong: the middleware floor under the closed loop. A plain Fast DDS ping-pong of
// the loop's own messages with the loop's own topics and QoS (deploy/dds/topics.yaml and the
// XML profiles), on a domain of its own:
//   ping: at 1 kHz on an absolute CLOCK_MONOTONIC schedule, writes JointState k and waits for the
//         TorqueCommand answering k (futex, 1 ms deadline);
//   pong: answers each JointState from its reader's listener, as scara_controller does;
//   record: (optional third process) reads both topics with the monitor's reliable deep reader
//         profile, as scara_monitor does, so the ping-pong can carry the loop's extra reader.
// --clock realtime|lockstep picks the readers' profiles as the loop's nodes do on that clock.
// The round trip is stamped in ping's reader listener (as the plant stamps the loop latency),
// so the two figures measure the same thing. Prints one JSON object with the percentiles.

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "scara/dds/clock.hpp"
#include "scara/dds/config.hpp"
#include "scara/dds/realtime.hpp"
#include "scara/dds/participant.hpp"
#include "scara/dds/signals.hpp"
#include "scara_msgsPubSubTypes.h"

namespace fdds = eprosima::fastdds::dds;
using eprosima::fastrtps::types::ReturnCode_t;

namespace {

class PongListener : public fdds::DataReaderListener {
 public:
  explicit PongListener(fdds::DataWriter*& writer) : writer_(writer) {}
  void on_data_available(fdds::DataReader* reader) override {
    fdds::SampleInfo info;
    while (reader->take_next_sample(&state_, &info) == ReturnCode_t::RETCODE_OK) {
      if (!info.valid_data || writer_ == nullptr) continue;
      command_.seq(command_.seq() + 1);
      command_.state_seq(state_.seq());
      command_.state_send_time_ns(state_.send_time_ns());
      command_.controller_id(1);
      command_.send_time_ns(scara::dds::monotonic_ns());
      writer_->write(&command_);
    }
  }

 private:
  fdds::DataWriter*& writer_;
  scara::msg::JointState state_;
  scara::msg::TorqueCommand command_;
};

// The monitor's side: takes every sample of a topic and counts it.
template <typename Sample>
class RecordListener : public fdds::DataReaderListener {
 public:
  std::atomic<std::uint64_t> taken{0};
  void on_data_available(fdds::DataReader* reader) override {
    fdds::SampleInfo info;
    while (reader->take_next_sample(&sample_, &info) == ReturnCode_t::RETCODE_OK) {
      if (info.valid_data) taken.fetch_add(1, std::memory_order_relaxed);
    }
  }

 private:
  Sample sample_;
};

class PingListener : public fdds::DataReaderListener {
 public:
  std::atomic<std::uint64_t> answered{~0ULL};
  std::atomic<std::int64_t> received_ns{0};
  std::atomic<std::uint32_t> wake{0};
  void on_data_available(fdds::DataReader* reader) override {
    fdds::SampleInfo info;
    while (reader->take_next_sample(&command_, &info) == ReturnCode_t::RETCODE_OK) {
      if (!info.valid_data) continue;
      received_ns.store(scara::dds::monotonic_ns(), std::memory_order_relaxed);
      answered.store(command_.state_seq(), std::memory_order_release);
      wake.fetch_add(1, std::memory_order_release);
      scara::dds::futex_wake_all(wake);
    }
  }

 private:
  scara::msg::TorqueCommand command_;
};

double percentile_us(std::vector<std::int64_t> sorted, double p) {
  if (sorted.empty()) return 0.0;
  const auto rank = static_cast<std::size_t>(std::max(1.0, std::ceil(p * static_cast<double>(sorted.size()))));
  return static_cast<double>(sorted[std::min(rank, sorted.size()) - 1]) / 1000.0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Fast DDS ping-pong of the loop's messages and QoS (a benchmark baseline)"};
  std::string role;
  std::string config_path = "deploy/dds/topics.yaml";
  int domain = -1;
  long periods = 10000;
  std::string clock = "lockstep";
  app.add_option("--role", role, "ping, pong or record")->required()->check(CLI::IsMember({"ping", "pong", "record"}));
  app.add_option("--clock", clock, "select the readers' profiles as the loop does on this clock")
      ->check(CLI::IsMember({"lockstep", "realtime"}));
  app.add_option("--dds-config", config_path, "topics/QoS/domain config")->check(CLI::ExistingFile);
  app.add_option("--domain", domain, "DDS domain id")->required()->check(CLI::Range(0, 232));
  int expect_readers = 1;
  app.add_option("--expect-readers", expect_readers, "ping: state readers to wait for (2 with a record process)")
      ->check(CLI::PositiveNumber);
  bool keep_cpu_awake = false;
  app.add_flag("--keep-cpu-awake", keep_cpu_awake, "ping: keep its CPU from going idle, as scara_plant --keep-cpu-awake");
  app.add_option("--periods", periods, "ping: round trips to measure at 1 kHz")->check(CLI::PositiveNumber);
  bool back_to_back = false;
  app.add_flag("--back-to-back", back_to_back,
               "ping: the next round trip starts as soon as the answer is in, as a lockstep period does (no 1 kHz "
               "pacing); prints mean_period_us, the floor a lockstep period of this method is compared with");
  CLI11_PARSE(app, argc, argv);
  scara::dds::install_stop_signals();
  try {
    const scara::dds::DdsConfig config = scara::dds::load_dds_config(config_path);
    scara::dds::Participant participant(config, scara::dds::resolve_domain(domain, config), "pingpong-" + role);
    fdds::Topic* state = participant.topic(config.state, fdds::TypeSupport(new scara::msg::JointStatePubSubType()));
    fdds::Topic* command = participant.topic(config.command, fdds::TypeSupport(new scara::msg::TorqueCommandPubSubType()));
    const bool realtime = clock == "realtime";
    if (role == "record") {
      RecordListener<scara::msg::JointState> states;
      RecordListener<scara::msg::TorqueCommand> commands;
      participant.reader(state, config.monitor_reader_profile, &states);
      participant.reader(command, config.monitor_reader_profile, &commands);
      scara::dds::wait_for_stop();
      std::printf("{\"states\": %llu, \"commands\": %llu}\n", static_cast<unsigned long long>(states.taken.load()),
                  static_cast<unsigned long long>(commands.taken.load()));
      return 0;
    }
    if (role == "pong") {
      fdds::DataWriter* writer = nullptr;
      PongListener listener(writer);
      writer = participant.writer(command, config.command.writer_profile);
      participant.reader(state, config.state.reader_profile_for(realtime), &listener);
      scara::dds::wait_for_stop();
      return 0;
    }
    PingListener listener;
    fdds::DataWriter* writer = participant.writer(state, config.state.writer_profile);
    participant.reader(command, config.command.reader_profile_for(realtime), &listener);
    if (!scara::dds::wait_until([&] { return scara::dds::matched_readers(writer) >= expect_readers; }, 20.0)) {
      std::fprintf(stderr, "scara_bench_pingpong: no pong matched on domain %d within 20 s\n", domain);
      return 4;
    }
    std::unique_ptr<scara::dds::KeepCpuAwake> awake;
    if (keep_cpu_awake) awake = std::make_unique<scara::dds::KeepCpuAwake>();
    scara::msg::JointState sample;
    std::vector<std::int64_t> round_trips;
    round_trips.reserve(static_cast<std::size_t>(periods));
    long missed = 0;
    const std::int64_t period_ns = 1'000'000;
    // Back to back: each round trip may take up to a second (a lost answer is a miss, not a hang).
    const std::int64_t wait_ns = back_to_back ? 1'000'000'000 : period_ns;
    const std::int64_t start = scara::dds::monotonic_ns() + 50 * period_ns;
    scara::dds::sleep_until_ns(start);
    for (long k = 0; k < periods && !scara::dds::stop_requested(); ++k) {
      const std::int64_t tick = back_to_back ? scara::dds::monotonic_ns() : start + k * period_ns;
      if (!back_to_back) scara::dds::sleep_until_ns(tick);
      const std::uint32_t seen = listener.wake.load(std::memory_order_acquire);
      const std::int64_t send_ns = scara::dds::monotonic_ns();
      sample.seq(static_cast<unsigned long long>(k));
      sample.send_time_ns(send_ns);
      writer->write(&sample);
      std::uint32_t observed = seen;
      while (listener.answered.load(std::memory_order_acquire) != static_cast<std::uint64_t>(k) &&
             scara::dds::monotonic_ns() < tick + wait_ns) {
        scara::dds::futex_wait_until(listener.wake, observed, tick + wait_ns);
        observed = listener.wake.load(std::memory_order_acquire);
      }
      if (listener.answered.load(std::memory_order_acquire) == static_cast<std::uint64_t>(k)) {
        round_trips.push_back(listener.received_ns.load(std::memory_order_relaxed) - send_ns);
      } else {
        ++missed;
      }
    }
    const double mean_period_us =
        static_cast<double>(scara::dds::monotonic_ns() - start) / 1e3 / static_cast<double>(std::max(periods, 1L));
    std::sort(round_trips.begin(), round_trips.end());
    std::printf("{\"samples\": %zu, \"missed\": %ld, \"p50\": %.3f, \"p90\": %.3f, \"p99\": %.3f, \"p999\": %.3f, "
                "\"max\": %.3f, \"mean_period_us\": %.3f}\n",
                round_trips.size(), missed, percentile_us(round_trips, 0.5), percentile_us(round_trips, 0.9),
                percentile_us(round_trips, 0.99), percentile_us(round_trips, 0.999), percentile_us(round_trips, 1.0),
                mean_period_us);
    return 0;
  } catch (const std::exception& error) {
    std::fprintf(stderr, "scara_bench_pingpong: %s\n", error.what());
    return 2;
  }
}

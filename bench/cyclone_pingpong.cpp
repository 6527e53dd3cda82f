// scara_bench_cyclone_pingpong: the Cyclone DDS counterpart of scara_bench_pingpong, with the same
// harness: JointState out at 1 kHz on an absolute CLOCK_MONOTONIC schedule, TorqueCommand back from
// the pong's reader listener, the round trip stamped in ping's reader listener; the loop's topics
// and the QoS of the same XML profiles (translated by scara::cyclone::QosProfiles), on a domain of
// its own, over Cyclone's loopback-only config (CYCLONEDDS_URI). Prints one JSON object.

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "cyclone_dds.hpp"
#include "scara/dds/clock.hpp"
#include "scara/dds/config.hpp"
#include "scara/dds/realtime.hpp"
#include "scara/dds/signals.hpp"
#include "scara_msgs.h"

namespace {

struct Pong {
  dds_entity_t writer = 0;
  scara_msg_TorqueCommand command{};
};

void pong_on_state(dds_entity_t reader, void* arg) {
  auto* pong = static_cast<Pong*>(arg);
  scara_msg_JointState state{};
  void* samples[1] = {&state};
  dds_sample_info_t info{};
  while (dds_take(reader, samples, &info, 1, 1) > 0) {
    if (!info.valid_data || pong->writer == 0) continue;
    pong->command.seq += 1;
    pong->command.state_seq = state.seq;
    pong->command.state_send_time_ns = state.send_time_ns;
    pong->command.controller_id = 1;
    pong->command.send_time_ns = scara::dds::monotonic_ns();
    dds_write(pong->writer, &pong->command);
  }
}

struct Ping {
  std::atomic<std::uint64_t> answered{~0ULL};
  std::atomic<std::int64_t> received_ns{0};
  std::atomic<std::uint32_t> wake{0};
};

void ping_on_command(dds_entity_t reader, void* arg) {
  auto* ping = static_cast<Ping*>(arg);
  scara_msg_TorqueCommand command{};
  void* samples[1] = {&command};
  dds_sample_info_t info{};
  while (dds_take(reader, samples, &info, 1, 1) > 0) {
    if (!info.valid_data) continue;
    ping->received_ns.store(scara::dds::monotonic_ns(), std::memory_order_relaxed);
    ping->answered.store(command.state_seq, std::memory_order_release);
    ping->wake.fetch_add(1, std::memory_order_release);
    scara::dds::futex_wake_all(ping->wake);
  }
}

double percentile_us(const std::vector<std::int64_t>& sorted, double p) {
  if (sorted.empty()) return 0.0;
  const auto rank = static_cast<std::size_t>(std::max(1.0, std::ceil(p * static_cast<double>(sorted.size()))));
  return static_cast<double>(sorted[std::min(rank, sorted.size()) - 1]) / 1000.0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Cyclone DDS ping-pong of the loop's messages and QoS (a benchmark baseline)"};
  std::string role;
  std::string config_path = "deploy/dds/topics.yaml";
  int domain = -1;
  long periods = 10000;
  std::string clock = "lockstep";
  app.add_option("--role", role, "ping or pong")->required()->check(CLI::IsMember({"ping", "pong"}));
  app.add_option("--clock", clock, "select the readers' profiles as the loop does on this clock")
      ->check(CLI::IsMember({"lockstep", "realtime"}));
  app.add_option("--dds-config", config_path, "topics/QoS/domain config")->check(CLI::ExistingFile);
  app.add_option("--domain", domain, "DDS domain id")->required()->check(CLI::Range(0, 232));
  bool keep_cpu_awake = false;
  app.add_flag("--keep-cpu-awake", keep_cpu_awake, "ping: keep its CPU from going idle, as scara_plant --keep-cpu-awake");
  app.add_option("--periods", periods, "ping: round trips to measure at 1 kHz")->check(CLI::PositiveNumber);
  CLI11_PARSE(app, argc, argv);
  scara::dds::install_stop_signals();
  try {
    scara::cyclone::require_cyclone_config();
    const scara::dds::DdsConfig config = scara::dds::load_dds_config(config_path);
    const scara::cyclone::QosProfiles profiles(scara::cyclone::default_profiles_path(config_path));
    scara::cyclone::Participant participant(scara::dds::resolve_domain(domain, config), "cyclone-pingpong-" + role);
    const dds_entity_t state = participant.topic(config.state, &scara_msg_JointState_desc);
    const dds_entity_t command = participant.topic(config.command, &scara_msg_TorqueCommand_desc);
    const bool realtime = clock == "realtime";
    if (role == "pong") {
      Pong pong;
      pong.writer = participant.writer(command, profiles.writer(config.command.writer_profile), "command writer");
      participant.reader(state, profiles.reader(config.state.reader_profile_for(realtime)), pong_on_state, &pong, "state reader");
      scara::dds::wait_for_stop();
      return 0;
    }
    Ping ping;
    const dds_entity_t writer = participant.writer(state, profiles.writer(config.state.writer_profile), "state writer");
    participant.reader(command, profiles.reader(config.command.reader_profile_for(realtime)), ping_on_command, &ping,
                       "command reader");
    const std::int64_t give_up = scara::dds::monotonic_ns() + 20'000'000'000LL;
    while (scara::cyclone::matched_readers(writer) < 1 && scara::dds::monotonic_ns() < give_up) {
      scara::dds::sleep_until_ns(scara::dds::monotonic_ns() + 10'000'000);
    }
    if (scara::cyclone::matched_readers(writer) < 1) {
      std::fprintf(stderr, "scara_bench_cyclone_pingpong: no pong matched on domain %d within 20 s\n", domain);
      return 4;
    }
    std::unique_ptr<scara::dds::KeepCpuAwake> awake;
    if (keep_cpu_awake) awake = std::make_unique<scara::dds::KeepCpuAwake>();
    scara_msg_JointState sample{};
    std::vector<std::int64_t> round_trips;
    round_trips.reserve(static_cast<std::size_t>(periods));
    long missed = 0;
    const std::int64_t period_ns = 1'000'000;
    const std::int64_t start = scara::dds::monotonic_ns() + 50 * period_ns;
    for (long k = 0; k < periods && !scara::dds::stop_requested(); ++k) {
      const std::int64_t tick = start + k * period_ns;
      scara::dds::sleep_until_ns(tick);
      std::uint32_t observed = ping.wake.load(std::memory_order_acquire);
      const std::int64_t send_ns = scara::dds::monotonic_ns();
      sample.seq = static_cast<std::uint64_t>(k);
      sample.send_time_ns = send_ns;
      dds_write(writer, &sample);
      while (ping.answered.load(std::memory_order_acquire) != static_cast<std::uint64_t>(k) &&
             scara::dds::monotonic_ns() < tick + period_ns) {
        scara::dds::futex_wait_until(ping.wake, observed, tick + period_ns);
        observed = ping.wake.load(std::memory_order_acquire);
      }
      if (ping.answered.load(std::memory_order_acquire) == static_cast<std::uint64_t>(k)) {
        round_trips.push_back(ping.received_ns.load(std::memory_order_relaxed) - send_ns);
      } else {
        ++missed;
      }
    }
    std::sort(round_trips.begin(), round_trips.end());
    std::printf("{\"samples\": %zu, \"missed\": %ld, \"p50\": %.3f, \"p90\": %.3f, \"p99\": %.3f, \"p999\": %.3f, "
                "\"max\": %.3f}\n",
                round_trips.size(), missed, percentile_us(round_trips, 0.5), percentile_us(round_trips, 0.9),
                percentile_us(round_trips, 0.99), percentile_us(round_trips, 0.999), percentile_us(round_trips, 1.0));
    return 0;
  } catch (const std::exception& error) {
    std::fprintf(stderr, "scara_bench_cyclone_pingpong: %s\n", error.what());
    return 2;
  }
}

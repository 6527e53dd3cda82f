#pragma once
// Interop test helpers, on top of the Fast DDS tests' helpers (tests/dds/process.hpp: Child, which
// starts a command in its own process group with FASTRTPS_DEFAULT_PROFILES_FILE set to the
// project's loopback profile and stops it by that group, never by name; read_json, fresh_dir,
// launch, inproc, max_metric_difference). Here: CYCLONEDDS_URI for the Cyclone children, and one
// distributed run mixing Fast DDS nodes, Cyclone controllers and the Cyclone observer.
#include <signal.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <optional>

#include <nlohmann/json.hpp>

#include "../dds/process.hpp"

namespace scara::interop_test {

using test::Child;
using test::inproc;
using test::kBuild;
using test::kProfiles;
using test::kSource;
using test::kTopics;
using test::launch;
using test::max_metric_difference;
using test::read_file;
using test::read_json;

inline const std::string kCycloneConfig = kSource + "/deploy/dds/cyclonedds.xml";
inline const std::string kScenario = kSource + "/deploy/scenarios/default.yaml";

// The deployment's placement of `role` under `clock` (deploy/placement.yaml, read by
// deploy/placement, as deploy/launch applies it) as a command prefix: taskset for the CPUs,
// chrt for SCHED_FIFO. Empty when the placement does not apply on this machine. The realtime
// interop runs are placed like a deployment: unplaced, a CPU hog (stress-ng) starved their loop.
inline std::vector<std::string> placement_prefix(const std::string& clock, const std::string& role) {
  const std::string command = "python3 " + kSource + "/deploy/placement --clock " + clock + " --role " + role;
  std::FILE* pipe = ::popen(command.c_str(), "r");
  if (pipe == nullptr) return {};
  char line[128] = {};
  const bool read = std::fgets(line, sizeof line, pipe) != nullptr;
  ::pclose(pipe);
  std::istringstream fields(read ? line : "none");
  std::string cpus;
  int priority = 0;
  if (!(fields >> cpus >> priority) || cpus == "none") return {};
  std::vector<std::string> prefix{"taskset", "-c", cpus};
  if (priority > 0) prefix.insert(prefix.end(), {"chrt", "-f", std::to_string(priority)});
  return prefix;
}

// Every child inherits CYCLONEDDS_URI from the test process: the shipped loopback config. Call at
// the start of each test (idempotent).
inline void use_cyclone_loopback_config() {
  ::setenv("CYCLONEDDS_URI", ("file://" + kCycloneConfig).c_str(), 1);
}

// argv run with CYCLONEDDS_URI unset (value empty: unset) or set to `value`, through env(1).
inline std::vector<std::string> with_cyclone_uri(const std::optional<std::string>& value,
                                                 const std::vector<std::string>& argv) {
  std::vector<std::string> out{"/usr/bin/env"};
  if (value) {
    out.push_back("CYCLONEDDS_URI=" + *value);
  } else {
    out.insert(out.end(), {"-u", "CYCLONEDDS_URI"});
  }
  out.insert(out.end(), argv.begin(), argv.end());
  return out;
}

inline std::string fresh_dir(const std::string& name) { return test::fresh_dir("interop-" + name); }

// Polls `path` until it contains `text`, or timeout_s passes.
using test::wait_for_text;

inline std::string node(const std::string& name) {
  return kBuild + "/components/nodes/" + name + "/scara_" + name;
}
inline std::string cyclone(const std::string& name) {
  return kBuild + (name == "observer" ? "/components/nodes/cyclone_observer/scara_cyclone_" : "/components/nodes/cyclone_controller/scara_cyclone_") +
         name;
}

// One distributed run: Fast DDS plant, trajgen and monitor; one or two controllers (Fast DDS or
// Cyclone); the Cyclone observer. Every publisher waits for every reader of its topics, the
// observer included, so nothing is published before all readers are matched.
struct LoopRun {
  std::string dir;
  int domain = 0;
  std::string clock = "lockstep";
  std::string duration = "2";
  std::string kind = "fadsc";  // every controller's control law (and the monitor's report)
  struct Controller {
    std::string vendor;  // "fastdds" | "cyclone"
    std::string role = "active";
    int id = 1;
    std::vector<std::string> extra = {};
  };
  std::vector<std::string> plant_extra;
  std::vector<Controller> controllers;
  // Non-empty: every Cyclone process runs under `strace -f` writing its socket sends here
  // (<prefix>-observer.txt, <prefix>-controllerN.txt).
  std::string strace_prefix;

  std::unique_ptr<Child> observer, monitor, trajgen, plant;
  std::vector<std::unique_ptr<Child>> controller_processes;
  std::string plant_log() const { return dir + "/plant.log"; }
  std::string controller_log(std::size_t i) const {
    return dir + "/controller" + std::to_string(i) + "-" + controllers.at(i).vendor + ".log";
  }

  std::vector<std::string> common() const {
    return {"--scenario", kScenario, "--dds-config", kTopics, "--domain", std::to_string(domain)};
  }

  // Start order matters for discovery (docs/interop.md): the Fast DDS participants announce
  // themselves only to the unicast discovery ports of participant indices 0..3 of 127.0.0.1
  // (Fast DDS's default maxInitialPeersRange of 4), the Cyclone ones to indices 0..50. Each
  // participant takes the lowest free index, so the Fast DDS nodes are started first and each is
  // waited for until it has created its participant (its first log line names the domain):
  // they take indices 0..3 and all meet; the Cyclone processes come after and reach everyone.
  void start() {
    use_cyclone_loopback_config();
    const auto n = static_cast<int>(controllers.size());
    auto with = [&](std::vector<std::string> argv, const std::vector<std::string>& extra) {
      const auto c = common();
      argv.insert(argv.end(), c.begin(), c.end());
      argv.insert(argv.end(), extra.begin(), extra.end());
      return argv;
    };
    // Controller 0 has the active controller's placement, the others the standby's.
    auto placed = [&](const std::string& role, std::vector<std::string> argv) {
      std::vector<std::string> out = placement_prefix(clock, role);
      out.insert(out.end(), argv.begin(), argv.end());
      return out;
    };
    auto controller_role = [](int i) { return std::string(i == 0 ? "controller" : "standby"); };
    const std::string created = "domain " + std::to_string(domain);
    auto started = [&](const std::string& log) {
      if (!wait_for_text(log, created, 30.0)) start_error += log + " never reported its participant; ";
    };
    monitor = std::make_unique<Child>(
        placed("monitor", with({node("monitor")}, {"--out", dir + "/monitor", "--clock", clock, "--controller", kind})),
        dir + "/monitor.log");
    started(dir + "/monitor.log");
    trajgen = std::make_unique<Child>(
        placed("trajgen", with({node("trajgen")}, {"--expect-reference-readers", std::to_string(n + 2)})),
        dir + "/trajgen.log");
    started(dir + "/trajgen.log");
    controller_processes.resize(static_cast<std::size_t>(n));
    for (int i = 0; i < n; ++i) {
      const auto index = static_cast<std::size_t>(i);
      if (controllers[index].vendor != "fastdds") continue;
      std::vector<std::string> args{"--expect-command-readers", "2", "--kind", kind, "--id",
                                    std::to_string(controllers[index].id)};
      args.insert(args.end(), controllers[index].extra.begin(), controllers[index].extra.end());
      controller_processes[index] =
          std::make_unique<Child>(placed(controller_role(i), with({node("controller")}, args)), controller_log(index));
      started(controller_log(index));
    }
    std::vector<std::string> plant_args{"--clock", clock, "--duration", duration, "--expect-state-readers",
                                        std::to_string(n + 3), "--expect-metrics-readers", "2"};
    plant_args.insert(plant_args.end(), plant_extra.begin(), plant_extra.end());
    plant = std::make_unique<Child>(placed("plant", with({node("plant")}, plant_args)), plant_log());
    started(plant_log());
    auto traced = [&](const std::string& name, std::vector<std::string> argv) {
      if (strace_prefix.empty()) return argv;
      std::vector<std::string> out{"/usr/bin/strace", "-f", "-qq", "-e", "trace=sendto,sendmsg,sendmmsg,connect",
                                   "-o", strace_prefix + "-" + name + ".txt"};
      out.insert(out.end(), argv.begin(), argv.end());
      return out;
    };
    observer = std::make_unique<Child>(
        placed("monitor", traced("observer", with({cyclone("observer")}, {"--out", dir + "/observer.json"}))),
        dir + "/observer.log");
    for (int i = 0; i < n; ++i) {
      const auto index = static_cast<std::size_t>(i);
      if (controllers[index].vendor != "cyclone") continue;
      std::vector<std::string> args{"--expect-command-readers", "2", "--kind", kind, "--id",
                                    std::to_string(controllers[index].id), "--role", controllers[index].role,
                                    "--summary", dir + "/controller" + std::to_string(i) + "-summary.json"};
      args.insert(args.end(), controllers[index].extra.begin(), controllers[index].extra.end());
      controller_processes[index] =
          std::make_unique<Child>(placed(controller_role(i), traced("controller" + std::to_string(i),
                                                                    with({cyclone("controller")}, args))),
                                  controller_log(index));
    }
  }
  std::string start_error;  // empty when every Fast DDS node created its participant

  // Waits for the plant and the monitor, then stops the controllers, trajgen and observer by
  // their process groups. Returns the plant's exit code.
  int finish(double plant_timeout_s) {
    int plant_code = plant->wait(plant_timeout_s);
    if (plant_code == -1) plant_code = plant->stop();
    monitor_code = monitor->wait(20.0);
    if (monitor_code == -1) monitor_code = monitor->stop();
    for (auto& c : controller_processes) controller_codes.push_back(c->stop());
    trajgen_code = trajgen->stop();
    observer_code = observer->stop();
    return plant_code;
  }

  int monitor_code = -1, trajgen_code = -1, observer_code = -1;
  std::vector<int> controller_codes;
};

}  // namespace scara::interop_test

#pragma once
// Interop test helpers: start the Fast DDS nodes and the Cyclone executables of one run, each in
// its own process group with its own log, stop them by that group (never by name), read their
// JSON. Fast DDS children get FASTRTPS_DEFAULT_PROFILES_FILE = deploy/dds/fastdds_profiles.xml,
// Cyclone children CYCLONEDDS_URI = deploy/dds/cyclonedds.xml: every packet stays on 127.0.0.1.
#include <signal.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>

namespace scara::interop_test {

inline const std::string kSource = SCARA_SOURCE_DIR;
inline const std::string kBuild = SCARA_BINARY_DIR;
inline const std::string kProfiles = kSource + "/deploy/dds/fastdds_profiles.xml";
inline const std::string kCycloneConfig = kSource + "/deploy/dds/cyclonedds.xml";
inline const std::string kTopics = kSource + "/deploy/dds/topics.yaml";
inline const std::string kScenario = kSource + "/deploy/scenarios/default.yaml";

enum class Env { kLoopback, kNoCycloneConfig, kCustomCycloneUri };

class Child {
 public:
  // stdout+stderr to `log`. kLoopback: both vendors' loopback configs; kNoCycloneConfig:
  // CYCLONEDDS_URI unset; kCustomCycloneUri: CYCLONEDDS_URI = `uri`.
  Child(const std::vector<std::string>& argv, const std::string& log, Env env = Env::kLoopback,
        const std::string& uri = "")
      : log_(log) {
    pid_ = ::fork();
    if (pid_ == 0) {
      ::setpgid(0, 0);
      ::setenv("FASTRTPS_DEFAULT_PROFILES_FILE", kProfiles.c_str(), 1);
      if (env == Env::kLoopback) {
        ::setenv("CYCLONEDDS_URI", ("file://" + kCycloneConfig).c_str(), 1);
      } else if (env == Env::kNoCycloneConfig) {
        ::unsetenv("CYCLONEDDS_URI");
      } else {
        ::setenv("CYCLONEDDS_URI", uri.c_str(), 1);
      }
      if (!log.empty()) {
        FILE* out = std::freopen(log.c_str(), "w", stdout);
        if (out != nullptr) ::dup2(::fileno(stdout), 2);
      }
      std::vector<char*> args;
      for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
      args.push_back(nullptr);
      ::execv(args[0], args.data());
      ::_exit(127);
    }
    ::setpgid(pid_, pid_);
  }
  ~Child() {
    if (running()) {
      signal_group(SIGKILL);
      wait(5.0);
    }
  }
  Child(const Child&) = delete;
  Child& operator=(const Child&) = delete;

  pid_t pid() const { return pid_; }
  const std::string& log() const { return log_; }
  bool running() const { return pid_ > 0 && !done_; }
  void signal_group(int sig) const {
    if (pid_ > 0 && !done_) ::kill(-pid_, sig);
  }
  // Exit code (128 + signal if killed), or -1 on timeout.
  int wait(double timeout_s) {
    if (done_) return code_;
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
    for (;;) {
      int status = 0;
      const pid_t r = ::waitpid(pid_, &status, WNOHANG);
      if (r == pid_) {
        done_ = true;
        code_ = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
        return code_;
      }
      if (std::chrono::steady_clock::now() > deadline) return -1;
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
  }
  // SIGTERM to the group, then SIGKILL after grace_s.
  int stop(double grace_s = 5.0) {
    if (!running()) return code_;
    signal_group(SIGTERM);
    const int code = wait(grace_s);
    if (code != -1) return code;
    signal_group(SIGKILL);
    return wait(5.0);
  }

 private:
  std::string log_;
  pid_t pid_ = -1;
  bool done_ = false;
  int code_ = -1;
};

inline std::string read_file(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

inline nlohmann::json read_json(const std::string& path) { return nlohmann::json::parse(read_file(path)); }

inline std::string fresh_dir(const std::string& name) {
  const std::filesystem::path dir = std::filesystem::path(kBuild) / "test-runs" / "interop" / name;
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir.string();
}

// Polls `path` until it contains `text`, or timeout_s passes.
inline bool wait_for_text(const std::string& path, const std::string& text, double timeout_s) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  while (std::chrono::steady_clock::now() < deadline) {
    if (read_file(path).find(text) != std::string::npos) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return false;
}

inline std::string node(const std::string& name) {
  return kBuild + "/components/" + name + "/node/scara_" + name;
}
inline std::string cyclone(const std::string& name) {
  return kBuild + "/components/controller/cyclone/scara_cyclone_" + name;
}

inline std::vector<std::string> inproc(const std::string& out, const std::string& duration) {
  return {kBuild + "/components/inproc/scara_inproc", "--scenario-dir", kSource + "/deploy/scenarios", "--out", out,
          "--duration", duration, "--quiet"};
}

// Largest absolute difference of the per-joint tracking figures of two reports.
inline double max_metric_difference(const nlohmann::json& a, const nlohmann::json& b) {
  double worst = 0.0;
  for (std::size_t j = 0; j < 4; ++j) {
    for (const char* key : {"mape", "iae", "iae_mean"}) {
      const double d = std::abs(a["joints"][j][key].get<double>() - b["joints"][j][key].get<double>());
      if (!(d <= worst)) worst = d;  // NaN propagates as a failure
    }
  }
  return worst;
}

// One distributed run: Fast DDS plant, trajgen and monitor; one or two controllers (Fast DDS or
// Cyclone); the Cyclone observer. Every publisher waits for every reader of its topics, the
// observer included, so nothing is published before all readers are matched.
struct LoopRun {
  std::string dir;
  int domain = 0;
  std::string clock = "lockstep";
  std::string duration = "2";
  struct Controller {
    std::string vendor;  // "fastdds" | "cyclone"
    std::string role = "active";
  };
  std::vector<Controller> controllers;

  std::unique_ptr<Child> observer, monitor, trajgen, plant;
  std::vector<std::unique_ptr<Child>> controller_processes;

  std::vector<std::string> common() const {
    return {"--scenario", kScenario, "--dds-config", kTopics, "--domain", std::to_string(domain)};
  }

  void start() {
    const auto n = static_cast<int>(controllers.size());
    auto with = [&](std::vector<std::string> argv, const std::vector<std::string>& extra) {
      const auto c = common();
      argv.insert(argv.end(), c.begin(), c.end());
      argv.insert(argv.end(), extra.begin(), extra.end());
      return argv;
    };
    observer = std::make_unique<Child>(
        with({cyclone("observer")}, {"--out", dir + "/observer.json"}), dir + "/observer.log");
    monitor = std::make_unique<Child>(
        with({node("monitor")}, {"--out", dir + "/monitor", "--clock", clock}), dir + "/monitor.log");
    trajgen = std::make_unique<Child>(
        with({node("trajgen")}, {"--expect-reference-readers", std::to_string(n + 2)}), dir + "/trajgen.log");
    for (int i = 0; i < n; ++i) {
      const Controller& c = controllers[static_cast<std::size_t>(i)];
      const std::string log = dir + "/controller" + std::to_string(i) + "-" + c.vendor + ".log";
      if (c.vendor == "fastdds") {
        controller_processes.push_back(
            std::make_unique<Child>(with({node("controller")}, {"--expect-command-readers", "3"}), log));
      } else {
        controller_processes.push_back(std::make_unique<Child>(
            with({cyclone("controller")}, {"--expect-command-readers", "3", "--role", c.role, "--summary",
                                           dir + "/controller" + std::to_string(i) + "-summary.json"}),
            log));
      }
    }
    plant = std::make_unique<Child>(
        with({node("plant")}, {"--clock", clock, "--duration", duration, "--expect-state-readers",
                               std::to_string(n + 3), "--expect-metrics-readers", "2"}),
        dir + "/plant.log");
  }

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

#pragma once
// Test helpers: run a command in its own process group, wait with a timeout, stop it by its own
// process group (never by name), read JSON and files.
#include <signal.h>
#include <sys/prctl.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <set>
#include <vector>

#include <nlohmann/json.hpp>

#include "shm_segments.hpp"  // tests/support: shm_segments, segments_left_since

namespace scara::test {

inline const std::string kSource = SCARA_SOURCE_DIR;
inline const std::string kBuild = SCARA_BINARY_DIR;
inline const std::string kProfiles = kSource + "/deploy/dds/fastdds_profiles.xml";
inline const std::string kTopics = kSource + "/deploy/dds/topics.yaml";

class Child {
 public:
  // stdout+stderr to `log`.
  Child(const std::vector<std::string>& argv, const std::string& log, bool with_profiles = true) {
    std::fflush(nullptr);  // the child's freopen would otherwise write the parent's buffered output again
    pid_ = ::fork();
    if (pid_ == 0) {
      ::setpgid(0, 0);
      // Dies with the test process, even when ctest kills it on a timeout: nothing outlives a test.
      ::prctl(PR_SET_PDEATHSIG, SIGKILL);
      if (with_profiles) {
        ::setenv("FASTRTPS_DEFAULT_PROFILES_FILE", kProfiles.c_str(), 1);
      } else {
        ::unsetenv("FASTRTPS_DEFAULT_PROFILES_FILE");
      }
      if (!log.empty()) {
        FILE* out = std::freopen(log.c_str(), "w", stdout);
        if (out != nullptr) ::dup2(::fileno(stdout), 2);
      }
      std::vector<char*> args;
      for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
      args.push_back(nullptr);
      ::execvp(args[0], args.data());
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
  bool running() const { return pid_ > 0 && !done_; }
  void signal_group(int sig) const {
    if (pid_ > 0) ::kill(-pid_, sig);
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
  // SIGTERM, then SIGKILL after grace_s.
  int stop(double grace_s = 5.0) {
    if (!running()) return code_;
    signal_group(SIGTERM);
    const int code = wait(grace_s);
    if (code != -1) return code;
    signal_group(SIGKILL);
    return wait(5.0);
  }

 private:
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

// The plant's live status (DDS-free, RUN/live_plant.json), or null while it has not been written.
inline nlohmann::json live_plant(const std::string& dir) {
  try {
    return read_json(dir + "/live_plant.json");
  } catch (const std::exception&) {
    return nullptr;
  }
}

// Waits until the file at `path` contains `text` (false after `timeout_s`). The one copy for every
// test folder (dds, fault, interop).
inline bool wait_for_text(const std::string& path, const std::string& text, double timeout_s) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  while (std::chrono::steady_clock::now() < deadline) {
    if (read_file(path).find(text) != std::string::npos) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return false;
}

inline std::string fresh_dir(const std::string& name) {
  const std::string dir = kBuild + "/test-runs/" + name;
  std::string command = "rm -rf '" + dir + "' && mkdir -p '" + dir + "'";
  if (std::system(command.c_str()) != 0) return dir;
  return dir;
}

// deploy/launch (multi-process) with the test's own domain.
inline std::vector<std::string> launch(const std::string& out, int domain, const std::string& clock,
                                       const std::string& duration, std::vector<std::string> extra = {}) {
  std::vector<std::string> argv{"python3", kSource + "/deploy/launch", "--build-dir", kBuild, "--out", out,
                                "--duration", duration, "--clock", clock, "--domain", std::to_string(domain)};
  argv.insert(argv.end(), extra.begin(), extra.end());
  return argv;
}

inline std::vector<std::string> inproc(const std::string& out, const std::string& duration,
                                       std::vector<std::string> extra = {}) {
  std::vector<std::string> argv{kBuild + "/components/inproc/scara_inproc", "--scenario-dir",
                                kSource + "/deploy/scenarios", "--out", out, "--duration", duration, "--quiet"};
  argv.insert(argv.end(), extra.begin(), extra.end());
  return argv;
}

inline double max_metric_difference(const nlohmann::json& a, const nlohmann::json& b) {
  double worst = 0.0;
  for (std::size_t j = 0; j < 4; ++j) {
    for (const char* key : {"mape", "iae", "iae_mean", "tau_rms", "tau_tv_per_s"}) {
      const double d = std::abs(a["joints"][j][key].get<double>() - b["joints"][j][key].get<double>());
      if (d > worst) worst = d;
    }
  }
  return worst;
}

}  // namespace scara::test

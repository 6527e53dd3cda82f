#include "shm_segments.hpp"

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <system_error>
#include <thread>

#include <gtest/gtest.h>

namespace scara::test {

namespace {
constexpr const char* kShm = "/dev/shm";

std::set<std::string> mapped_segments(const std::string& prefix) {
  const std::string path = std::string(kShm) + "/" + prefix;
  std::set<std::string> mapped;
  std::error_code error;
  for (const auto& entry : std::filesystem::directory_iterator("/proc", error)) {
    std::ifstream maps(entry.path() / "maps");
    for (std::string line; std::getline(maps, line);) {
      const auto at = line.find(path);
      if (at != std::string::npos) mapped.insert(line.substr(at + 9, line.find(' ', at) - at - 9));
    }
  }
  return mapped;
}
}  // namespace

std::set<std::string> shm_segments(const std::string& prefix) {
  std::set<std::string> names;
  std::error_code error;
  for (const auto& entry : std::filesystem::directory_iterator(kShm, error)) {
    const std::string name = entry.path().filename().string();
    if (name.rfind(prefix, 0) == 0) names.insert(name);
  }
  return names;
}

std::vector<std::string> segments_left_since(const std::set<std::string>& before,
                                             const std::string& prefix) {
  const std::set<std::string> mapped = mapped_segments(prefix);
  std::vector<std::string> left;
  for (const std::string& name : shm_segments(prefix)) {
    if (before.count(name) == 0 && mapped.count(name) == 0) left.push_back(name);
  }
  return left;
}

std::size_t remove_segments_left_since(const std::set<std::string>& before,
                                       const std::string& prefix) {
  const std::vector<std::string> first = segments_left_since(before, prefix);
  if (first.empty()) return 0;
  std::this_thread::sleep_for(std::chrono::milliseconds(50));
  const std::vector<std::string> second = segments_left_since(before, prefix);
  std::size_t removed = 0;
  for (const std::string& name : second) {
    if (std::find(first.begin(), first.end(), name) == first.end()) continue;
    std::error_code error;
    if (std::filesystem::remove(std::filesystem::path(kShm) / name, error)) ++removed;
  }
  return removed;
}

namespace {
// Every test binary that starts nodes (directly, not through deploy/launch) removes at its end the
// data-sharing segments its processes left: those SIGKILLed on purpose, and any that crashed.
class SegmentJanitor : public ::testing::Environment {
 public:
  void SetUp() override { before_ = shm_segments(); }
  void TearDown() override { remove_segments_left_since(before_); }

 private:
  std::set<std::string> before_;
};

const auto* const kJanitor = ::testing::AddGlobalTestEnvironment(new SegmentJanitor);
}  // namespace

}  // namespace scara::test

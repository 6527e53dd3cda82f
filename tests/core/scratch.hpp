#pragma once
// A scratch folder of this test process's own (TempDir()/scara-test-<pid>/NAME), so that test
// runs of several checkouts on one machine never share files.

#include <filesystem>
#include <string>

#include <gtest/gtest.h>
#include <unistd.h>

namespace scara::test {

inline std::filesystem::path scratch_dir(const std::string& name) {
  const auto dir = std::filesystem::path(::testing::TempDir()) / ("scara-test-" + std::to_string(::getpid())) / name;
  std::filesystem::create_directories(dir);
  return dir;
}

}  // namespace scara::test

// tests/support/shm_segments: what every test binary's janitor removes at its end, on real files
// in /dev/shm: a new segment no process maps goes, one this process maps stays, an old one stays.
// The files carry a prefix of their own, not fast_datasharing_: ctest runs test processes two at a
// time, and the janitor of the other one would rightly take an unmapped new fast_datasharing_ file
// for a leak and remove it under this test (a fresh-clone CI failed so).
#include "shm_segments.hpp"

#include <fcntl.h>
#include <sys/mman.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>

namespace {

const std::string kPrefix = "scara_shm_segments_test_";

std::string segment(const char* tag) {
  return kPrefix + std::to_string(::getpid()) + "_" + tag;
}

TEST(ShmSegments, OnlyNewSegmentsThatNoLiveProcessMapsAreRemoved) {
  const std::filesystem::path shm = "/dev/shm";
  const std::string old_one = segment("old"), left = segment("left"), mapped = segment("mapped");
  std::ofstream(shm / old_one) << "x";
  const std::set<std::string> before = scara::test::shm_segments(kPrefix);
  ASSERT_TRUE(before.count(old_one));
  std::ofstream(shm / left) << "x";
  const int fd = ::open((shm / mapped).c_str(), O_RDWR | O_CREAT, 0600);
  ASSERT_GE(fd, 0);
  ASSERT_EQ(::ftruncate(fd, 4096), 0);
  void* map = ::mmap(nullptr, 4096, PROT_READ | PROT_WRITE, MAP_SHARED, fd, 0);
  ASSERT_NE(map, MAP_FAILED);
  const auto found = scara::test::segments_left_since(before, kPrefix);
  EXPECT_EQ(std::count(found.begin(), found.end(), left), 1);
  EXPECT_EQ(std::count(found.begin(), found.end(), mapped), 0) << "mapped by this live process";
  EXPECT_GE(scara::test::remove_segments_left_since(before, kPrefix), 1u);
  EXPECT_FALSE(std::filesystem::exists(shm / left));
  EXPECT_TRUE(std::filesystem::exists(shm / mapped));
  EXPECT_TRUE(std::filesystem::exists(shm / old_one)) << "there before: not ours";
  ::munmap(map, 4096);
  ::close(fd);
  std::filesystem::remove(shm / mapped);
  std::filesystem::remove(shm / old_one);
}

}  // namespace

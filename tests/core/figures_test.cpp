// deploy/figures, run as a user would: every figure file is produced and is a non-empty PNG.

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "scratch.hpp"

namespace {

bool is_png(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  char magic[8] = {};
  in.read(magic, 8);
  return in.gcount() == 8 && std::string(magic + 1, 3) == "PNG";
}

TEST(Figures, RegeneratesThePapersFiguresFromFreshTraces) {
  const std::filesystem::path runs = scara::test::scratch_dir("figures_runs");
  std::filesystem::remove_all(runs);
  const std::string command = "SCARA_BUILD_DIR=" + std::string(SCARA_BINARY_DIR) + " " + SCARA_SOURCE_DIR +
                              "/deploy/figures --make-traces --runs " + runs.string() + " > /dev/null";
  ASSERT_EQ(std::system(command.c_str()), 0);
  for (int number = 4; number <= 9; ++number) {
    const auto png = runs / "figures" / ("figure" + std::to_string(number) + ".png");
    ASSERT_TRUE(std::filesystem::exists(png)) << png;
    EXPECT_GT(std::filesystem::file_size(png), 1000u) << png;
    EXPECT_TRUE(is_png(png)) << png;
  }
}

TEST(Figures, TimingFiguresFromARunFolder) {
  // The files a distributed run writes (latency_histogram.csv, deadline_misses.csv), as the monitor writes them.
  const std::filesystem::path run = std::filesystem::path(::testing::TempDir()) / "figures_timing";
  std::filesystem::remove_all(run);
  std::filesystem::create_directories(run);
  std::ofstream(run / "latency_histogram.csv") << "bin_us,count\n120,3\n250,40\n251,38\n700,2\n20000,1\n";
  std::ofstream(run / "deadline_misses.csv") << "t,period,source\n0.001000,1,plant\n0.004000,4,state_late\n"
                                                "0.005000,5,reference_gap\n";
  const std::string command = std::string(SCARA_SOURCE_DIR) + "/deploy/figures --timing " + run.string() +
                              " --timing-only --out " + (run / "figures").string() + " > /dev/null";
  ASSERT_EQ(std::system(command.c_str()), 0);
  for (const char* name : {"latency_histogram.png", "deadline_misses.png"}) {
    const auto png = run / "figures" / name;
    ASSERT_TRUE(std::filesystem::exists(png)) << png;
    EXPECT_GT(std::filesystem::file_size(png), 1000u) << png;
    EXPECT_TRUE(is_png(png)) << png;
  }
}

TEST(Figures, NamesTheMissingTraceWhenThereIsNone) {
  const std::filesystem::path runs = scara::test::scratch_dir("figures_empty");
  std::filesystem::create_directories(runs);
  const std::string command = std::string(SCARA_SOURCE_DIR) + "/deploy/figures --runs " + runs.string() +
                              " > " + (runs / "err.txt").string() + " 2>&1";
  EXPECT_NE(std::system(command.c_str()), 0);
  std::ifstream err(runs / "err.txt");
  const std::string text((std::istreambuf_iterator<char>(err)), std::istreambuf_iterator<char>());
  EXPECT_NE(text.find("missing trace"), std::string::npos) << text;
}

}  // namespace

// deploy/figures, run as a user would: every figure file is produced and is a non-empty PNG.

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>

namespace {

bool is_png(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  char magic[8] = {};
  in.read(magic, 8);
  return in.gcount() == 8 && std::string(magic + 1, 3) == "PNG";
}

TEST(Figures, RegeneratesThePapersFiguresFromFreshTraces) {
  const std::filesystem::path runs = std::filesystem::path(::testing::TempDir()) / "figures_runs";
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

TEST(Figures, NamesTheMissingTraceWhenThereIsNone) {
  const std::filesystem::path runs = std::filesystem::path(::testing::TempDir()) / "figures_empty";
  std::filesystem::create_directories(runs);
  const std::string command = std::string(SCARA_SOURCE_DIR) + "/deploy/figures --runs " + runs.string() +
                              " > " + (runs / "err.txt").string() + " 2>&1";
  EXPECT_NE(std::system(command.c_str()), 0);
  std::ifstream err(runs / "err.txt");
  const std::string text((std::istreambuf_iterator<char>(err)), std::istreambuf_iterator<char>());
  EXPECT_NE(text.find("missing trace"), std::string::npos) << text;
}

}  // namespace

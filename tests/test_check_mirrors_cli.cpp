// `humanpt check-mirrors --config F`, the live mirror check, as a user runs it: complex images rendered by
// psvs_render through a misaligned left virtual camera (truth: the renderer's psvs.left_rotation_deg), read by
// a config that assumes aligned mirrors; and the exit codes.
#include <humanpt/test/process.hpp>

#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <regex>
#include <unistd.h>

namespace fs = std::filesystem;
using humanpt::test::run_shell;

namespace {

const std::string kBin = HUMANPT_BIN_DIR;
const std::string kExample = std::string(HUMANPT_SOURCE_DIR) + "/configs/psvs_example.yaml";

std::string example_with(const std::string& psvs_extra, const std::string& tail) {
  std::string s = humanpt::test::read_text(kExample);
  const auto at = s.find("\npsvs:\n");
  EXPECT_NE(at, std::string::npos);
  s.insert(at + 7, psvs_extra);
  return s + tail;
}

class CheckMirrorsLive : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = fs::temp_directory_path() / ("humanpt_check_mirrors_" + std::to_string(getpid()));
    fs::create_directories(dir_);
    for (const auto& [name, rot] : {std::pair<std::string, std::string>{"turned", "[0.25, -0.1, 0.3]"},
                                    {"aligned", "[0, 0, 0]"}}) {
      std::ofstream(dir_ / (name + "_render.yaml")) << example_with("  left_rotation_deg: " + rot + "\n", "");
      const auto r = run_shell(kBin + "/psvs_render --config " + (dir_ / (name + "_render.yaml")).string() + " --out " +
                               (dir_ / name).string() + " --count 8 --seed 777 --conditions nominal");
      ASSERT_EQ(r.code, 0) << r.out;
      std::ofstream(dir_ / (name + ".yaml"))
          << example_with("", "\nimage_source:\n  files: [\"" + (dir_ / name).string() + "/*.png\"]\n");
    }
  }
  static void TearDownTestSuite() { fs::remove_all(dir_); }
  static std::string cmd(const std::string& config, const std::string& extra = "") {
    return kBin + "/humanpt check-mirrors --config " + (dir_ / config).string() + " " + extra;
  }
  static fs::path dir_;
};
fs::path CheckMirrorsLive::dir_;

}  // namespace

TEST_F(CheckMirrorsLive, MeasuresTheTurnOfTheLeftCameraEveryFrameAndOnAverage) {
  const auto r = run_shell(cmd("turned.yaml"));
  EXPECT_EQ(r.code, 1) << r.out;  // 0.25 deg about x alone is 6 px of rows: out of the 2.5 px tolerance
  int frames = 0;
  const std::regex frame_line(R"(frame +\d+: +([-+.0-9]+) +([-+.0-9]+) +([-+.0-9]+) deg)");
  for (std::sregex_iterator it(r.out.begin(), r.out.end(), frame_line), end; it != end; ++it) {
    ++frames;
    EXPECT_NEAR(std::stod((*it)[1]), 0.25, 0.04) << it->str();
    EXPECT_NEAR(std::stod((*it)[2]), -0.10, 0.04) << it->str();
    EXPECT_NEAR(std::stod((*it)[3]), 0.30, 0.2) << it->str();
  }
  EXPECT_EQ(frames, 8) << r.out;
  std::smatch m;
  ASSERT_TRUE(std::regex_search(r.out, m, std::regex(R"(mean of 8 frames: ([-+.0-9]+) ([-+.0-9]+) ([-+.0-9]+) deg)")))
      << r.out;
  EXPECT_NEAR(std::stod(m[1]), 0.25, 0.02);
  EXPECT_NEAR(std::stod(m[2]), -0.10, 0.02);
  EXPECT_NEAR(std::stod(m[3]), 0.30, 0.05);
  EXPECT_NE(r.out.find("does NOT hold"), std::string::npos);
  EXPECT_NE(r.out.find("psvs.left_rotation_deg"), std::string::npos) << "the way out is not offered";
}

TEST_F(CheckMirrorsLive, ImagesOnTheCommandLineReplaceTheConfigsSource) {
  // The aligned config's own source reads the aligned images; given the turned ones, it measures those.
  const auto r = run_shell(cmd("aligned.yaml", (dir_ / "turned").string()));
  EXPECT_EQ(r.code, 1) << r.out;
  std::smatch m;
  ASSERT_TRUE(std::regex_search(r.out, m, std::regex(R"(mean of 8 frames: ([-+.0-9]+) )"))) << r.out;
  EXPECT_NEAR(std::stod(m[1]), 0.25, 0.02);
}

TEST_F(CheckMirrorsLive, AlignedMirrorsHoldAndFramesCanBeLimited) {
  const auto r = run_shell(cmd("aligned.yaml", "--frames 3"));
  EXPECT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("mean of 3 frames"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("holds"), std::string::npos);
}

TEST_F(CheckMirrorsLive, RefusesBadArgumentsNamingThem) {
  auto r = run_shell(cmd("aligned.yaml", "--from " + dir_.string()));
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.out.find("not both"), std::string::npos) << r.out;
  r = run_shell(cmd("aligned.yaml", "--frames 0"));
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.out.find("--frames"), std::string::npos) << r.out;
  r = run_shell(kBin + "/humanpt check-mirrors " + (dir_ / "turned" / "nominal_000.png").string());
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.out.find("need --config"), std::string::npos) << r.out;
    r = run_shell(cmd("nothing.yaml"));
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.out.find("nothing.yaml"), std::string::npos) << r.out;
}

TEST_F(CheckMirrorsLive, SaysSoWhenNoFrameShowsTheTob) {
  // A frame without light sources: a uniform dark image of the camera's size.
  const fs::path empty = dir_ / "empty";
  fs::create_directories(empty);
  {
    std::ofstream f(empty / "blank.pgm", std::ios::binary);
    f << "P5\n1280 1024\n255\n" << std::string(1280 * 1024, char(20));
  }
  std::ofstream(dir_ / "empty.yaml") << example_with("", "\nimage_source:\n  files: [\"" + (empty / "blank.pgm").string() + "\"]\n");
  const auto r = run_shell(cmd("empty.yaml"));
  EXPECT_EQ(r.code, 3) << r.out;
  EXPECT_NE(r.out.find("not found in any of 1 frames"), std::string::npos) << r.out;
}

// `humanpt detect` without image files: the config's image source (synthetic frames, a video, a
// camera), --frames, Ctrl-C, and a camera that cannot be opened (an error naming it, never a signal).
#include <humanpt/test/process.hpp>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/videoio.hpp>

#include <cmath>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <unistd.h>

namespace fs = std::filesystem;
using humanpt::test::Ended;

namespace {

const std::string kBin = HUMANPT_BIN_DIR;
const std::string kSrc = HUMANPT_SOURCE_DIR;

std::string read(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// configs/psvs_example.yaml (or camera_example.yaml) with the image source replaced.
fs::path variant(const fs::path& dir, const std::string& name, const std::string& base, const std::string& component,
                 const std::string& section) {
  std::string text = read(kSrc + "/configs/" + base);
  const auto at = text.find("  image_source: psvs_camera:");
  const auto end = text.find('\n', at);
  text.replace(at, end - at, "  image_source: psvs_camera:" + component);
  // Drop the example's own image_source section, if any, and put ours at the end.
  if (const auto s = text.find("\nimage_source:\n"); s != std::string::npos) {
    const auto next = text.find("\n\n", s + 1);
    text.erase(s, next - s);
  }
  text += "\nimage_source:\n" + section;
  const fs::path file = dir / name;
  std::ofstream(file) << text;
  return file;
}

std::vector<nlohmann::json> json_lines(const std::string& text) {
  std::vector<nlohmann::json> out;
  std::stringstream ss(text);
  for (std::string line; std::getline(ss, line);)
    if (!line.empty() && line[0] == '{') out.push_back(nlohmann::json::parse(line));
  return out;
}

class DetectSources : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("humanpt_detect_sources_" + std::to_string(getpid()));
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_;
};

}  // namespace

// Synthetic frames of two known poses: --frames 3 gives three rows, each G at the rendered ^C t_G.
TEST_F(DetectSources, SyntheticSourceStopsAfterFramesAndFindsTheRenderedPose) {
  const fs::path cfg = variant(dir_, "synthetic.yaml", "psvs_example.yaml", "synthetic",
                               "  poses: [[5, -10, 600, 0, 0, 0], [-20, 15, 650, 10, 5, 0]]\n  loop: true\n");
  const Ended e = humanpt::test::run_process(
      {kBin + "/humanpt", "detect", "--config", cfg.string(), "--json", "--frames", "3"}, dir_, 120, "syn");
  ASSERT_EQ(e.exit_code, 0) << e.out << e.err;
  const auto rows = json_lines(e.out);
  ASSERT_EQ(rows.size(), 3u) << e.out;
  const double truth[2][3] = {{5, -10, 600}, {-20, 15, 650}};
  for (std::size_t k = 0; k < rows.size(); ++k) {
    ASSERT_TRUE(rows[k]["ok"].get<bool>()) << rows[k].dump();
    for (int i = 0; i < 3; ++i) EXPECT_NEAR(rows[k]["G_mm"][i].get<double>(), truth[k % 2][i], 0.3) << rows[k].dump();
    EXPECT_NEAR(rows[k]["ypr_deg"][0].get<double>(), k % 2 ? 10 : 0, 0.3) << rows[k].dump();
  }
}

// A video written here from rendered frames: every frame is read and found.
TEST_F(DetectSources, VideoSourceReadsEveryFrame) {
  const Ended render = humanpt::test::run_process(
      {kBin + "/psvs_render", "--config", kSrc + "/configs/psvs_example.yaml", "--out", (dir_ / "png").string(),
       "--count", "4", "--seed", "515", "--conditions", "nominal"},
      dir_, 120, "render");
  ASSERT_EQ(render.exit_code, 0) << render.out << render.err;
  const fs::path video = dir_ / "tob.avi";
  {
    cv::VideoWriter w(video.string(), cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), 25, cv::Size(1280, 1024), false);
    if (!w.isOpened()) GTEST_SKIP() << "OpenCV cannot write an MJPG .avi here";
    for (int i = 0; i < 4; ++i) {
      char name[64];
      std::snprintf(name, sizeof name, "nominal_%03d.png", i);
      w.write(cv::imread((dir_ / "png" / name).string(), cv::IMREAD_GRAYSCALE));
    }
  }
  const fs::path cfg = variant(dir_, "video.yaml", "psvs_example.yaml", "video", "  video: " + video.string() + "\n");
  const Ended e = humanpt::test::run_process({kBin + "/humanpt", "detect", "--config", cfg.string(), "--json"}, dir_, 120,
                                             "video");
  ASSERT_EQ(e.exit_code, 0) << e.out << e.err;
  const auto rows = json_lines(e.out);
  ASSERT_EQ(rows.size(), 4u) << e.out;
  for (const auto& r : rows) EXPECT_EQ(r["n_sources"].get<int>(), 3) << r.dump();
}

// A looping source runs until Ctrl-C: the rows so far are printed, the exit code is 130.
TEST_F(DetectSources, CtrlCEndsAnEndlessSource) {
  const fs::path cfg =
      variant(dir_, "endless.yaml", "psvs_example.yaml", "synthetic", "  poses: [[0, 0, 600, 0, 0, 0]]\n  loop: true\n");
  humanpt::test::Process p({kBin + "/humanpt", "detect", "--config", cfg.string()}, dir_, "endless");
  ASSERT_TRUE(p.wait_until([&] { return read(dir_ / "endless.out").find("\nok ") != std::string::npos; }, 60));
  p.signal(SIGINT);
  const Ended e = p.wait(30);
  EXPECT_EQ(e.exit_code, 130) << e.out << e.err;
  EXPECT_NE(e.err.find("stopped by SIGINT after"), std::string::npos) << e.err;
}

TEST_F(DetectSources, ACameraThatCannotBeOpenedIsAnErrorNamingIt) {
  const fs::path cfg = variant(dir_, "camera.yaml", "camera_example.yaml", "camera",
                               "  device: /dev/video97\n  exposure: 100\n  gain: 0\n  auto_exposure: false\n");
  const Ended e = humanpt::test::run_process({kBin + "/humanpt", "detect", "--config", cfg.string(), "--frames", "5"},
                                             dir_, 60, "cam");
  EXPECT_EQ(e.term_signal, 0);
  EXPECT_EQ(e.exit_code, 2) << e.out << e.err;
  EXPECT_NE(e.err.find("camera /dev/video97: cannot open"), std::string::npos) << e.err;
}

TEST_F(DetectSources, CameraSettingsAreCheckedBeforeTheDeviceIsOpened) {
  const struct { const char* section; const char* expected; } cases[] = {
      {"  device: /dev/video97\n  gain: -1\n", "image_source.gain: expected a gain"},
      {"  device: /dev/video97\n  exposure: .nan\n", "image_source.exposure"},
      {"  device: /dev/video97\n  fps: 0\n", "image_source.fps: expected a frame rate"},
      {"  device: /dev/video97\n  exposure: 100\n  auto_exposure: true\n", "auto_exposure is true"},
      {"  device: /dev/video97\n  brightness: 3\n", "brightness"},
  };
  for (const auto& c : cases) {
    const fs::path cfg = variant(dir_, "bad.yaml", "camera_example.yaml", "camera", c.section);
    const Ended e = humanpt::test::run_process({kBin + "/humanpt", "detect", "--config", cfg.string()}, dir_, 60, "bad");
    EXPECT_EQ(e.exit_code, 2) << c.section << e.err;
    EXPECT_NE(e.err.find(c.expected), std::string::npos) << c.section << e.err;
    EXPECT_EQ(e.err.find("cannot open"), std::string::npos) << "checked before opening: " << e.err;
  }
}

// The shipped example loads as far as its device: only the missing camera stops it.
TEST_F(DetectSources, TheCameraExampleIsAValidConfig) {
  const Ended e = humanpt::test::run_process(
      {kBin + "/humanpt", "detect", "--config", kSrc + "/configs/camera_example.yaml", "--frames", "1"}, dir_, 60, "ex");
  if (fs::exists("/dev/video0")) GTEST_SKIP() << "a camera is attached: not testing the error path";
  EXPECT_EQ(e.exit_code, 2) << e.err;
  EXPECT_NE(e.err.find("camera /dev/video0: cannot open"), std::string::npos) << e.err;
}

// A camera config with image files on the command line reads the files (it said
// "image_source.files: unknown key" before).
TEST_F(DetectSources, ACameraConfigReadsImageFilesGivenOnTheCommandLine) {
  const Ended render = humanpt::test::run_process(
      {kBin + "/psvs_render", "--config", kSrc + "/configs/psvs_example.yaml", "--out", (dir_ / "png").string(),
       "--count", "1", "--seed", "616", "--conditions", "nominal"},
      dir_, 120, "render");
  ASSERT_EQ(render.exit_code, 0) << render.err;
  const Ended e = humanpt::test::run_process({kBin + "/humanpt", "detect", "--config", kSrc + "/configs/camera_example.yaml",
                                              "--json", (dir_ / "png" / "nominal_000.png").string()},
                                             dir_, 60, "files");
  ASSERT_EQ(e.exit_code, 0) << e.err;
  const auto rows = json_lines(e.out);
  ASSERT_EQ(rows.size(), 1u) << e.out;
  EXPECT_TRUE(rows[0]["ok"].get<bool>()) << rows[0].dump();
}

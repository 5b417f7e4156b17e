// The psvs_camera image sources: the shared image check, files, video, camera, synthetic, and the
// plugin module loaded as a real shared library.
#include <humanpt/config.hpp>
#include <humanpt/errors.hpp>
#include <humanpt/plugin_loader.hpp>
#include <humanpt/psvs/image_sources.hpp>

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/videoio.hpp>

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <set>
#include <string>

namespace fs = std::filesystem;

namespace humanpt {
namespace {

constexpr int kW = 64, kH = 48;  // small frames keep the file tests fast

std::string psvs_yaml(int width = kW, int height = kH) {
  return "psvs: {image_width: " + std::to_string(width) + ", image_height: " + std::to_string(height) +
         ", au: 1400, av: 1400, u0R: 636.2, v0R: 509.1, u0L: 645.8, v0L: 511.4, b: 100}\n";
}

/// A grey test pattern: value = base + i + 2 j (mod 256), so that two different images differ.
cv::Mat pattern(int width, int height, int base, int type = CV_8UC1) {
  cv::Mat grey(height, width, CV_8UC1);
  for (int j = 0; j < height; ++j)
    for (int i = 0; i < width; ++i)
      grey.at<std::uint8_t>(j, i) = static_cast<std::uint8_t>((base + i + 2 * j) % 256);
  if (type == CV_8UC1) return grey;
  cv::Mat out;
  cv::Mat channels[] = {grey, grey, grey, cv::Mat(height, width, CV_8UC1, cv::Scalar(255))};
  cv::merge(channels, CV_MAT_CN(type), out);
  return out;
}

std::string check(const cv::Mat& in, cv::Mat& out, int bit_shift = 0) {
  return to_complex_image(in, out, kW, kH, bit_shift);
}

bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

// ---- to_complex_image -------------------------------------------------------------------------

TEST(ToComplexImage, GreyIsCopied) {
  const cv::Mat in = pattern(kW, kH, 3);
  cv::Mat out;
  ASSERT_EQ(check(in, out), "");
  EXPECT_EQ(out.type(), CV_8UC1);
  EXPECT_EQ(cv::countNonZero(in != out), 0);
  EXPECT_NE(out.data, in.data);
}

TEST(ToComplexImage, ColourBecomesLuminance) {
  const cv::Mat in(kH, kW, CV_8UC3, cv::Scalar(10, 100, 200));  // B, G, R
  cv::Mat out;
  ASSERT_EQ(check(in, out), "");
  EXPECT_EQ(out.type(), CV_8UC1);
  EXPECT_NEAR(out.at<std::uint8_t>(5, 5), 0.114 * 10 + 0.587 * 100 + 0.299 * 200, 1.0);
}

TEST(ToComplexImage, BgraBecomesLuminance) {
  const cv::Mat in(kH, kW, CV_8UC4, cv::Scalar(10, 100, 200, 7));
  cv::Mat out;
  ASSERT_EQ(check(in, out), "");
  EXPECT_NEAR(out.at<std::uint8_t>(5, 5), 0.114 * 10 + 0.587 * 100 + 0.299 * 200, 1.0);
}

TEST(ToComplexImage, SixteenBitIsRefusedWithoutBitShift) {
  cv::Mat out;
  const std::string why = check(cv::Mat(kH, kW, CV_16UC1, cv::Scalar(1000)), out);
  EXPECT_TRUE(contains(why, "16-bit")) << why;
  EXPECT_TRUE(contains(why, "image_source.bit_shift")) << why;
  EXPECT_TRUE(contains(why, "8 for full 16-bit")) << why;
  EXPECT_TRUE(out.empty());
}

TEST(ToComplexImage, SixteenBitIsShiftedAndSaturated) {
  cv::Mat in(kH, kW, CV_16UC1, cv::Scalar(0x1234));
  in.at<std::uint16_t>(0, 1) = 4095;
  in.at<std::uint16_t>(0, 2) = 5000;
  in.at<std::uint16_t>(0, 3) = 1000;
  cv::Mat out;
  ASSERT_EQ(check(in, out, 8), "");
  EXPECT_EQ(out.at<std::uint8_t>(0, 0), 0x12);
  ASSERT_EQ(check(in, out, 4), "");
  EXPECT_EQ(out.at<std::uint8_t>(0, 1), 255);  // 12-bit full scale
  EXPECT_EQ(out.at<std::uint8_t>(0, 2), 255);  // above 12 bits: saturated, not wrapped
  EXPECT_EQ(out.at<std::uint8_t>(0, 3), 1000 >> 4);
}

TEST(ToComplexImage, SixteenBitColourIsConverted) {
  cv::Mat out;
  ASSERT_EQ(check(cv::Mat(kH, kW, CV_16UC3, cv::Scalar(25600, 25600, 25600)), out, 8), "");
  EXPECT_EQ(out.at<std::uint8_t>(1, 1), 100);
}

TEST(ToComplexImage, FloatIsRefused) {
  cv::Mat out;
  const std::string why = check(cv::Mat(kH, kW, CV_32FC1, cv::Scalar(0.5)), out);
  EXPECT_TRUE(contains(why, "32F")) << why;
}

TEST(ToComplexImage, TwoChannelsAreRefused) {
  cv::Mat out;
  EXPECT_TRUE(contains(check(cv::Mat(kH, kW, CV_8UC2), out), "channel count 2"));
}

TEST(ToComplexImage, WrongSizeNamesBothSizes) {
  cv::Mat out;
  const std::string why = check(cv::Mat(24, 32, CV_8UC1, cv::Scalar(0)), out);
  EXPECT_TRUE(contains(why, "32x24")) << why;
  EXPECT_TRUE(contains(why, "64x48")) << why;
}

// ---- a temporary folder per test ----------------------------------------------------------------

class WithTempDir : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() / ("humanpt_" + std::string(info->test_suite_name()) + "_" +
                                        info->name() + "_" + std::to_string(getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  std::string path(const std::string& name) const { return (dir_ / name).string(); }
  std::string write(const std::string& name, const cv::Mat& img) const {
    fs::create_directories((dir_ / name).parent_path());
    EXPECT_TRUE(cv::imwrite(path(name), img)) << name;
    return path(name);
  }
  std::string write_text(const std::string& name, const std::string& text) const {
    std::ofstream(path(name)) << text;
    return path(name);
  }

  fs::path dir_;
};

Config config_with(const std::string& image_source_yaml, const std::string& extra = psvs_yaml()) {
  return Config::from_string(extra + "image_source: " + image_source_yaml + "\n", "test.yaml");
}

std::string quoted(const std::string& s) { return "\"" + s + "\""; }

template <class Source>
std::string construction_error(const Config& config) {
  try {
    Source source(config);
  } catch (const ConfigError& e) {
    return e.what();
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no error)";
}

/// Grabs until the end (at most `limit` times) and returns the names of the good frames.
std::vector<std::string> grab_names(ImageSource& source, int limit = 20) {
  std::vector<std::string> names;
  Frame f;
  for (int k = 0; k < limit; ++k) {
    const GrabStatus s = source.grab(f);
    if (s == GrabStatus::EndOfStream) break;
    if (s == GrabStatus::Ok) names.push_back(f.name);
  }
  return names;
}

// ---- files --------------------------------------------------------------------------------------

using FileSource = WithTempDir;

TEST_F(FileSource, ReadsGreyAndColourImages) {
  const std::string a = write("a.png", pattern(kW, kH, 0));
  const std::string b = write("b.png", pattern(kW, kH, 50, CV_8UC3));
  FileImageSource source(config_with("{files: [" + quoted(a) + ", " + quoted(b) + "]}"));
  Frame f;
  ASSERT_EQ(source.grab(f), GrabStatus::Ok) << source.last_error();
  EXPECT_EQ(f.name, a);
  EXPECT_EQ(f.index, 0u);
  EXPECT_EQ(cv::countNonZero(f.image != pattern(kW, kH, 0)), 0);
  ASSERT_EQ(source.grab(f), GrabStatus::Ok) << source.last_error();
  EXPECT_EQ(f.name, b);
  EXPECT_EQ(f.index, 1u);
  EXPECT_EQ(f.image.type(), CV_8UC1);
  EXPECT_EQ(cv::countNonZero(f.image != pattern(kW, kH, 50)), 0);  // grey BGR: luminance = grey
  EXPECT_EQ(source.grab(f), GrabStatus::EndOfStream);
}

TEST_F(FileSource, SixteenBitImageIsAnErrorNamingThePathAndBitShift) {
  const std::string p = write("deep.png", cv::Mat(kH, kW, CV_16UC1, cv::Scalar(40000)));
  FileImageSource source(config_with("{files: [" + quoted(p) + "]}"));
  Frame f;
  ASSERT_EQ(source.grab(f), GrabStatus::Error);
  EXPECT_TRUE(contains(source.last_error(), p + ": ")) << source.last_error();
  EXPECT_TRUE(contains(source.last_error(), "image_source.bit_shift")) << source.last_error();
}

TEST_F(FileSource, SixteenBitImageIsReadWithBitShift) {
  const std::string p = write("deep.png", cv::Mat(kH, kW, CV_16UC1, cv::Scalar(40000)));
  FileImageSource source(config_with("{files: [" + quoted(p) + "], bit_shift: 8}"));
  Frame f;
  ASSERT_EQ(source.grab(f), GrabStatus::Ok) << source.last_error();
  EXPECT_EQ(f.image.at<std::uint8_t>(3, 3), 40000 >> 8);
}

TEST_F(FileSource, WrongSizeIsAnErrorNamingPathAndSizes) {
  const std::string p = write("small.png", pattern(32, 24, 0));
  FileImageSource source(config_with("{files: " + quoted(p) + "}"));
  Frame f;
  ASSERT_EQ(source.grab(f), GrabStatus::Error);
  const std::string e = source.last_error();
  EXPECT_TRUE(contains(e, p) && contains(e, "32x24") && contains(e, "64x48")) << e;
}

TEST_F(FileSource, MissingFileGivesErrorThenContinues) {
  const std::string a = write("a.png", pattern(kW, kH, 0));
  const std::string missing = path("missing.png");
  const std::string c = write("c.png", pattern(kW, kH, 9));
  FileImageSource source(
      config_with("{files: [" + quoted(a) + ", " + quoted(missing) + ", " + quoted(c) + "]}"));
  Frame f;
  ASSERT_EQ(source.grab(f), GrabStatus::Ok);
  ASSERT_EQ(source.grab(f), GrabStatus::Error);
  EXPECT_EQ(source.last_error(), missing + ": cannot read image (missing or not an image)");
  EXPECT_EQ(f.name, a) << "the frame is left untouched on Error";
  ASSERT_EQ(source.grab(f), GrabStatus::Ok) << source.last_error();
  EXPECT_EQ(f.name, c);
  EXPECT_EQ(source.grab(f), GrabStatus::EndOfStream);
}

TEST_F(FileSource, FileThatIsNotAnImageGivesError) {
  const std::string p = write_text("fake.png", "not a png");
  FileImageSource source(config_with("{files: [" + quoted(p) + "]}"));
  Frame f;
  ASSERT_EQ(source.grab(f), GrabStatus::Error);
  EXPECT_TRUE(contains(source.last_error(), p + ": cannot read image")) << source.last_error();
}

TEST_F(FileSource, FolderExpandsToItsImagesSortedByName) {
  write("frames/c.png", pattern(kW, kH, 0));
  write("frames/a.bmp", pattern(kW, kH, 0));
  write("frames/b.PGM", pattern(kW, kH, 0));
  write("frames/sub/z.png", pattern(kW, kH, 0));  // subfolders are not searched
  write_text("frames/notes.txt", "ignored");
  FileImageSource source(config_with("{files: [" + quoted(path("frames")) + "]}"));
  const std::string d = path("frames");
  EXPECT_EQ(grab_names(source), (std::vector<std::string>{d + "/a.bmp", d + "/b.PGM", d + "/c.png"}));
}

TEST_F(FileSource, GlobPatternExpandsToSortedMatches) {
  write("img_2.png", pattern(kW, kH, 0));
  write("img_1.png", pattern(kW, kH, 0));
  write("other.png", pattern(kW, kH, 0));
  FileImageSource source(config_with("{files: [" + quoted(path("img_*.png")) + "]}"));
  EXPECT_EQ(grab_names(source), (std::vector<std::string>{path("img_1.png"), path("img_2.png")}));
}

TEST_F(FileSource, LoopStartsAgain) {
  const std::string a = write("a.png", pattern(kW, kH, 0));
  const std::string b = write("b.png", pattern(kW, kH, 1));
  FileImageSource source(config_with("{files: [" + quoted(a) + ", " + quoted(b) + "], loop: true}"));
  EXPECT_EQ(grab_names(source, 5), (std::vector<std::string>{a, b, a, b, a}));
}

TEST_F(FileSource, LoopEndsAfterAPassWithoutAnyImage) {
  FileImageSource source(config_with("{files: [" + quoted(path("none.png")) + "], loop: true}"));
  Frame f;
  EXPECT_EQ(source.grab(f), GrabStatus::Error);
  EXPECT_EQ(source.grab(f), GrabStatus::EndOfStream);
}

TEST_F(FileSource, RelativePathsFollowTheConfigFileAndKeepTheirName) {
  write("data/a.png", pattern(kW, kH, 0));
  const std::string cfg =
      write_text("cfg.yaml", psvs_yaml() + "image_source: {files: [data/a.png, data, \"data/*.png\"]}\n");
  FileImageSource source(Config::load(cfg));
  EXPECT_EQ(grab_names(source), (std::vector<std::string>{"data/a.png", "data/a.png", "data/a.png"}));
}

TEST_F(FileSource, ConfigErrorsNameTheKey) {
  fs::create_directories(path("empty"));
  write_text("empty/readme.txt", "no images here");
  EXPECT_TRUE(
      contains(construction_error<FileImageSource>(config_with("{loop: true}")), "image_source.files"));
  const std::string folder =
      construction_error<FileImageSource>(config_with("{files: [" + quoted(path("empty")) + "]}"));
  EXPECT_TRUE(contains(folder, "image_source.files[0]") && contains(folder, path("empty"))) << folder;
  EXPECT_TRUE(contains(folder, "no image files")) << folder;
  const std::string pattern_error =
      construction_error<FileImageSource>(config_with("{files: [" + quoted(path("*.tif")) + "]}"));
  EXPECT_TRUE(contains(pattern_error, "matches no file") && contains(pattern_error, path("*.tif")))
      << pattern_error;
  EXPECT_TRUE(contains(construction_error<FileImageSource>(config_with("{files: [a.png], lop: true}")),
                       "image_source.lop"));
  EXPECT_TRUE(contains(construction_error<FileImageSource>(config_with("{files: [a.png], bit_shift: 16}")),
                       "image_source.bit_shift"));
}

TEST_F(FileSource, PsvsSectionIsRequired) {
  const std::string e = construction_error<FileImageSource>(config_with("{files: [a.png]}", ""));
  EXPECT_TRUE(contains(e, "psvs")) << e;
}

// ---- video --------------------------------------------------------------------------------------

using VideoSource = WithTempDir;

/// Writes `count` BGR frames of uniform grey 40, 80, ... as MJPG in an .avi; "" when no writer is available.
std::string write_video(const std::string& file, int width, int height, int count) {
  cv::VideoWriter writer(file, cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), 25.0, cv::Size(width, height),
                         true);
  if (!writer.isOpened()) return "";
  for (int k = 0; k < count; ++k)
    writer.write(cv::Mat(height, width, CV_8UC3, cv::Scalar::all(40 * (k + 1))));
  writer.release();
  return file;
}

TEST_F(VideoSource, ReadsBackAWrittenVideo) {
  const std::string v = write_video(path("clip.avi"), kW, kH, 5);
  if (v.empty()) GTEST_SKIP() << "no MJPG video writer in this OpenCV build";
  VideoImageSource source(config_with("{video: " + quoted(v) + "}"));
  Frame f;
  for (int k = 0; k < 5; ++k) {
    ASSERT_EQ(source.grab(f), GrabStatus::Ok) << "frame " << k << ": " << source.last_error();
    EXPECT_EQ(f.index, static_cast<std::uint64_t>(k));
    EXPECT_EQ(f.image.type(), CV_8UC1);
    EXPECT_EQ(f.image.size(), cv::Size(kW, kH));
    EXPECT_NEAR(cv::mean(f.image)[0], 40 * (k + 1), 3.0) << "MJPG is lossy: 3 grey levels";
    EXPECT_NEAR(f.stamp_s, k / 25.0, 1e-9);
    EXPECT_EQ(f.name, v);
  }
  EXPECT_EQ(source.grab(f), GrabStatus::EndOfStream);
}

TEST_F(VideoSource, WrongFrameSizeIsAnError) {
  const std::string v = write_video(path("small.avi"), 32, 24, 2);
  if (v.empty()) GTEST_SKIP() << "no MJPG video writer in this OpenCV build";
  VideoImageSource source(config_with("{video: " + quoted(v) + "}"));
  Frame f;
  ASSERT_EQ(source.grab(f), GrabStatus::Error);
  EXPECT_TRUE(contains(source.last_error(), v) && contains(source.last_error(), "32x24"))
      << source.last_error();
}

TEST_F(VideoSource, MissingFileThrowsInputErrorNamingIt) {
  const std::string v = path("nothing.avi");
  try {
    VideoImageSource source(config_with("{video: " + quoted(v) + "}"));
    FAIL() << "no InputError";
  } catch (const InputError& e) {
    EXPECT_TRUE(contains(e.what(), v)) << e.what();
  }
}

TEST_F(VideoSource, FileThatIsNotAVideoThrowsInputError) {
  const std::string v = write_text("junk.avi", "not a video");
  EXPECT_THROW(VideoImageSource(config_with("{video: " + quoted(v) + "}")), InputError);
}

// ---- camera (there is none on the build machine: only the failures are tested) ------------------

TEST(CameraSource, MissingDeviceThrowsInputErrorNamingIt) {
  for (const std::string device : {"99", "/dev/video99"}) {
    try {
      CameraImageSource source(config_with("{device: " + device + "}"));
      FAIL() << "device " << device << " opened";
    } catch (const InputError& e) {
      EXPECT_TRUE(contains(e.what(), "camera " + device)) << e.what();
    }
  }
}

TEST(CameraSource, ConfigErrorsNameTheKey) {
  EXPECT_TRUE(contains(construction_error<CameraImageSource>(config_with("{device: 0, fps: -5}")),
                       "image_source.fps"));
  EXPECT_TRUE(contains(construction_error<CameraImageSource>(config_with("{device: 0, size: 3}")),
                       "image_source.size"));
  EXPECT_TRUE(
      contains(construction_error<CameraImageSource>(config_with("{fps: 30}")), "image_source.device"));
}

// ---- synthetic ----------------------------------------------------------------------------------

constexpr int kFullW = 1280, kFullH = 1024;

Config synthetic_config(const std::string& image_source_yaml) {
  return config_with(image_source_yaml,
                     psvs_yaml(kFullW, kFullH) + "render: {noise_sigma: 2, seed: 5, speck_count: 2}\n");
}

TEST(SyntheticSource, FramesHaveTheConfiguredSizeAndCount) {
  SyntheticImageSource source(
      synthetic_config("{poses: [[0, 0, 650, 0, 0, 0], [10, 5, 600, 5, -10, 3], [0, 0, 700, 0, 0, 20]]}"));
  Frame f;
  for (int k = 0; k < 3; ++k) {
    ASSERT_EQ(source.grab(f), GrabStatus::Ok);
    EXPECT_EQ(f.image.size(), cv::Size(kFullW, kFullH));
    EXPECT_EQ(f.image.type(), CV_8UC1);
    EXPECT_EQ(f.index, static_cast<std::uint64_t>(k));
    EXPECT_EQ(f.name, "synthetic");
    ASSERT_EQ(source.last_truth().size(), 3u);
    for (const auto& t : source.last_truth()) EXPECT_TRUE(t.visible_right && t.visible_left);
  }
  EXPECT_EQ(source.grab(f), GrabStatus::EndOfStream);
}

TEST(SyntheticSource, SameImagesAsTheRenderer) {
  const Config config = synthetic_config("{poses: [[0, 0, 650, 0, 0, 0], [10, 5, 600, 5, -10, 3]]}");
  SyntheticImageSource source(config);
  const PsvsRenderer renderer(PsvsModel(PsvsParams::from_config(config.section("psvs"))),
                              RenderOptions::from_config(config.section("render")));
  const StateVector states[] = {{0, 0, 650, 0, 0, 0}, {10, 5, 600, 5, -10, 3}};
  Frame f;
  for (int k = 0; k < 2; ++k) {
    ASSERT_EQ(source.grab(f), GrabStatus::Ok);
    cv::Mat expected;
    renderer.render(tob_discs(TobLayout{}, from_state(states[k])), expected, k);
    EXPECT_EQ(cv::countNonZero(f.image != expected), 0) << "frame " << k;
  }
}

TEST(SyntheticSource, FramesCycleThroughThePosesAndLoop) {
  SyntheticImageSource source(
      synthetic_config("{poses: [[0, 0, 650, 0, 0, 0], [0, 0, 700, 0, 0, 0]], frames: 3, loop: true}"));
  Frame f;
  const double expected_z[] = {650, 700, 650, 650, 700, 650};  // frames 0 1 2, then the loop restarts
  for (int k = 0; k < 6; ++k) {
    ASSERT_EQ(source.grab(f), GrabStatus::Ok);
    EXPECT_EQ(source.last_pose().translation().z(), expected_z[k]) << "frame " << k;
    EXPECT_EQ(f.index, static_cast<std::uint64_t>(k));
  }
}

TEST(SyntheticSource, ConfigErrorsNameTheKey) {
  EXPECT_TRUE(contains(construction_error<SyntheticImageSource>(
                           synthetic_config("{poses: [[0, 0, 650, 0, 0, 0], [1, 2, 3]]}")),
                       "image_source.poses[1]"));
  EXPECT_TRUE(contains(construction_error<SyntheticImageSource>(
                           synthetic_config("{poses: [[0, 0, 650, 0, 0, 0]], frames: 0}")),
                       "image_source.frames"));
  EXPECT_TRUE(contains(construction_error<SyntheticImageSource>(synthetic_config("{frames: 3}")),
                       "image_source.poses"));
  EXPECT_TRUE(contains(construction_error<SyntheticImageSource>(config_with(
                           "{poses: [[0, 0, 650, 0, 0, 0]]}", psvs_yaml() + "render: {noise_sigma: -1}\n")),
                       "render.noise_sigma"));
}

// ---- the plugin module --------------------------------------------------------------------------

using Plugin = WithTempDir;

TEST_F(Plugin, LoadsAsASharedLibraryWithFourImageSources) {
  const PluginLoader loader({HUMANPT_PLUGIN_DIR});
  const auto plugin = loader.load("psvs_camera");
  EXPECT_EQ(plugin->name(), "psvs_camera");
  EXPECT_EQ(plugin->path(), std::string(HUMANPT_PLUGIN_DIR) + "/humanpt_psvs_camera.so");
  std::set<std::string> names;
  for (const auto& c : plugin->components()) {
    EXPECT_EQ(c.role, Role::ImageSource) << c.name;
    names.insert(c.name);
  }
  EXPECT_EQ(names, (std::set<std::string>{"files", "video", "camera", "synthetic"}));
}

TEST_F(Plugin, CreatesWorkingSourcesAndPassesErrorsThrough) {
  const auto plugin = PluginLoader({HUMANPT_PLUGIN_DIR}).load("psvs_camera");
  const Config synthetic = synthetic_config("{poses: [[0, 0, 650, 0, 0, 0]]}");
  const auto source = plugin->create_image_source("synthetic", ComponentContext{&synthetic});
  Frame f;
  ASSERT_EQ(source->grab(f), GrabStatus::Ok);
  EXPECT_EQ(f.image.size(), cv::Size(kFullW, kFullH));

  const std::string a = write("a.png", pattern(kW, kH, 0));
  const Config files = config_with("{files: [" + quoted(a) + ", " + quoted(path("gone.png")) + "]}");
  const auto reader = plugin->create_image_source("files", ComponentContext{&files});
  EXPECT_EQ(reader->grab(f), GrabStatus::Ok);
  EXPECT_EQ(reader->grab(f), GrabStatus::Error);
  EXPECT_TRUE(contains(reader->last_error(), path("gone.png")));

  const Config bad = config_with("{fils: []}");
  EXPECT_THROW(plugin->create_image_source("files", ComponentContext{&bad}), ConfigError);
  const Config no_camera = config_with("{device: 99}");
  EXPECT_THROW(plugin->create_image_source("camera", ComponentContext{&no_camera}), InputError);
}

}  // namespace
}  // namespace humanpt

namespace humanpt {
namespace {

// The size is read from each format's header before decoding: files written by OpenCV in every format
// of the list, at the right size (read) and at a wrong one (refused with the header's size, not decoded).
TEST_F(FileSource, HeaderSizeOfEveryFormatIsReadBeforeDecoding) {
  for (const char* ext : {"png", "jpg", "bmp", "tif", "pgm", "ppm"}) {
    const bool colour = std::string(ext) == "ppm";
    const std::string good = write(std::string("good.") + ext, pattern(kW, kH, 1, colour ? CV_8UC3 : CV_8UC1));
    const std::string bad = write(std::string("bad.") + ext, pattern(kW + 3, kH - 5, 1, colour ? CV_8UC3 : CV_8UC1));
    FileImageSource source(config_with("{files: [" + quoted(good) + ", " + quoted(bad) + "]}"));
    Frame f;
    EXPECT_EQ(source.grab(f), GrabStatus::Ok) << ext << ": " << source.last_error();
    ASSERT_EQ(source.grab(f), GrabStatus::Error) << ext;
    EXPECT_EQ(source.last_error(), bad + ": image is 67x43 px (its header; not decoded), expected "
                                         "psvs.image_width x image_height = 64x48 px");
  }
}

// A name that exists is a file, even with glob characters; a missing one is tried as a pattern.
TEST_F(FileSource, ExistingNameWithGlobCharactersIsTakenLiterally) {
  const std::string odd = write("scan[1].png", pattern(kW, kH, 0));
  write("scan1.png", pattern(kW, kH, 5));  // what the pattern "scan[1].png" would match
  FileImageSource source(config_with("{files: [" + quoted(odd) + "]}"));
  EXPECT_EQ(grab_names(source), std::vector<std::string>{odd});
  FileImageSource as_pattern(config_with("{files: [" + quoted(path("scan[12].png")) + "]}"));
  EXPECT_EQ(grab_names(as_pattern), std::vector<std::string>{path("scan1.png")});
}

}  // namespace
}  // namespace humanpt

// `humanpt calibrate-camera` as a process on rendered board images: the files it writes, its exit codes.
#include "board_scenes.hpp"

#include <humanpt/camera_calibration/camera_files.hpp>

#include <humanpt/test/process.hpp>

#include <gtest/gtest.h>
#include <opencv2/core/persistence.hpp>
#include <opencv2/imgcodecs.hpp>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sys/wait.h>

namespace humanpt::calib {
namespace {

namespace fs = std::filesystem;
using namespace testing;

const std::string kBin = HUMANPT_BIN_DIR "/humanpt";

using Result = humanpt::test::Shell;
Result run(const std::string& args) { return humanpt::test::run_shell(kBin + " " + args); }

fs::path temp(const std::string& name) {
  const fs::path d = fs::path(::testing::TempDir()) / ("calibrate_camera_" + name);
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

// Rendered square-grid views written as PNG files; returns the file list.
std::string write_views(const fs::path& dir, int n) {
  BoardSpec spec;
  spec.kind = BoardKind::squares, spec.cols = 7, spec.rows = 5, spec.square_mm = 20, spec.pitch_mm = 30;
  BoardRenderOptions ro;
  ro.blur_sigma_px = 0.8, ro.noise_sigma = 2.0;
  const auto views = calibration_views(spec, test_camera(), n, ro, 3);
  std::string list;
  for (size_t i = 0; i < views.size(); ++i) {
    const fs::path f = dir / ("view" + std::to_string(i) + ".png");
    EXPECT_TRUE(cv::imwrite(f.string(), views[i].view.image));
    list += " " + f.string();
  }
  return list;
}

TEST(CalibrateCameraCommand, WritesTheCameraFilesReportAndPlots) {
  const fs::path d = temp("ok");
  const std::string images = write_views(d, 12);
  std::ofstream(d / "broken.png") << "not an image";
  const fs::path out = d / "out";
  const Result r = run("calibrate-camera --board squares --cols 7 --rows 5 --square-mm 20 --pitch-mm 30 --out " +
                       out.string() + images + " " + (d / "broken.png").string());
  ASSERT_EQ(r.code, 0) << r.out;
  for (const char* f : {"camera.yaml", "camera.xml", "report.txt", "view_rms.png", "residuals.png", "distortion.png",
                        "uncertainty.png"})
    EXPECT_TRUE(fs::exists(out / f)) << f;
  EXPECT_NE(r.out.find("broken.png: cannot read the image"), std::string::npos) << r.out;
  const CameraModel c = read_opencv_camera((out / "camera.yaml").string());
  const BoardCamera t = test_camera();
  EXPECT_NEAR(c.fx / t.fx, 1.0, 3e-3);
  EXPECT_NEAR(c.cx, t.cx, 1.5);
  std::ifstream rep(out / "report.txt");
  const std::string text((std::istreambuf_iterator<char>(rep)), std::istreambuf_iterator<char>());
  EXPECT_NE(text.find("REJECTED  " + (d / "broken.png").string()), std::string::npos);
  EXPECT_NE(text.find("Cross-validation"), std::string::npos);
  EXPECT_NE(text.find("fx ="), std::string::npos);
  // The projection uncertainty the report gives is the one camera.yaml's model and covariance give.
  {
    cv::FileStorage fsr((out / "camera.yaml").string(), cv::FileStorage::READ);
    cv::Mat cov;
    fsr[kCovarianceKey] >> cov;
    ASSERT_EQ(cov.rows, 9);
    ASSERT_EQ(cov.cols, 9);
    std::array<double, 81> cv81{};
    for (int k = 0; k < 81; ++k) cv81[size_t(k)] = cov.at<double>(k / 9, k % 9);
    const ProjectionUncertainty pu = projection_uncertainty(c, cv81);
    char want[96];
    std::snprintf(want, sizeof want, "median %.3f px over the image, largest %.3f px", pu.median_px, pu.max_px);
    EXPECT_NE(text.find(want), std::string::npos) << want << "\n" << text;
    EXPECT_GT(pu.max_px, pu.median_px);
    EXPECT_GT(pu.median_px, 0.0);
  }
  // The default pipeline: the boards found again through the calibrated lens.
  EXPECT_NE(text.find("Detection through the lens: "), std::string::npos) << text;
  EXPECT_NE(r.out.find("detection pass(es) through the lens"), std::string::npos) << r.out;
}

// Eight real views (ViSP's Franka set, tests/data) leave the image's corners without board points, and the
// five-coefficient lens fitted to them folds back there (k2 about 1.5, k3 about -5): the report says where
// the model has no ray instead of printing numbers from beyond the fold, and the plots mark it.
TEST(CalibrateCameraCommand, SaysWhereTheFittedLensFoldsBackOnRealViews) {
  const std::string franka = std::string(HUMANPT_SOURCE_DIR) + "/tests/data/visp_franka_eye_in_hand/franka_image-";
  std::string images;
  for (int i = 1; i <= 8; ++i) images += " " + franka + std::to_string(i) + ".png";
  const fs::path out = temp("franka") / "out";
  const Result r = run("calibrate-camera --board chessboard --cols 9 --rows 6 --square-mm 23.6 --out " + out.string() + images);
  ASSERT_EQ(r.code, 0) << r.out;
  const CameraModel c = read_opencv_camera((out / "camera.yaml").string());
  std::printf("Franka: k1 %.4f k2 %.4f k3 %.4f\n", c.dist[0], c.dist[1], c.dist[4]);
  EXPECT_FALSE(c.unproject_valid({0, 0}));   // an image corner: beyond the fold
  EXPECT_TRUE(c.unproject_valid({c.cx, c.cy}));
  std::ifstream rep(out / "report.txt");
  const std::string text((std::istreambuf_iterator<char>(rep)), std::istreambuf_iterator<char>());
  EXPECT_NE(text.find("the lens model folds back"), std::string::npos) << text;
  // Every figure of the uncertainty section is a finite number of a sensible size (none from beyond the fold).
  const auto at = text.find("Projection uncertainty");
  ASSERT_NE(at, std::string::npos);
  double median = 0, largest = 0;
  ASSERT_EQ(std::sscanf(text.c_str() + text.find("median", at), "median %lf px over the image, largest %lf", &median, &largest), 2);
  EXPECT_GT(median, 0.0);
  EXPECT_LT(largest, 100.0);
  EXPECT_TRUE(fs::exists(out / "uncertainty.png"));
  EXPECT_TRUE(fs::exists(out / "distortion.png"));
}

TEST(CalibrateCameraCommand, TooFewViewsIsExitThreeWithAdvice) {
  const fs::path d = temp("few");
  const std::string images = write_views(d, 2);
  const Result r = run("calibrate-camera --board squares --cols 7 --rows 5 --square-mm 20 --pitch-mm 30 --out " +
                       (d / "out").string() + images);
  EXPECT_EQ(r.code, 3) << r.out;
  EXPECT_NE(r.out.find("2 usable views, at least 4 needed"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("tilted"), std::string::npos) << r.out;
  EXPECT_FALSE(fs::exists(d / "out" / "camera.yaml"));
}

TEST(CalibrateCameraCommand, BadArgumentsAreExitTwoNamingTheOption) {
  const fs::path d = temp("bad");
  struct Case {
    std::string args, expect;
  } cases[] = {
      {"--board chess --cols 9 --rows 6 --square-mm 25 --out X a.png", "--board"},
      {"--board chessboard --cols nine --rows 6 --square-mm 25 --out X a.png", "--cols"},
      {"--board chessboard --cols 9 --rows 6 --square-mm -1 --out X a.png", "--square-mm"},
      {"--board squares --cols 7 --rows 5 --square-mm 20 --out X a.png", "--pitch-mm"},
      {"--board chessboard --cols 9 --rows 6 --square-mm 25 a.png", "--out"},
      {"--board chessboard --cols 9 --rows 6 --square-mm 25 --out X", "IMAGES"},
      {"--board chessboard --cols 9 --rows 6 --square-mm 25 --bogus 1 --out X a.png", "--bogus"},
      {"--board chessboard --cols 9 --rows 6 --square-mm 25 --lens-passes -1 --out X a.png", "--lens-passes"},
      {"--board chessboard --cols 9 --rows 6 --square-mm 25 --lens-passes two --out X a.png", "--lens-passes"},
  };
  for (const auto& c : cases) {
    const Result r = run("calibrate-camera " + c.args);
    EXPECT_EQ(r.code, 2) << c.args << "\n" << r.out;
    EXPECT_NE(r.out.find(c.expect), std::string::npos) << c.args << "\n" << r.out;
  }
}

}  // namespace
}  // namespace humanpt::calib

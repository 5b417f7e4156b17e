// Camera files: the OpenCV YAML round trip and its keys, the ViSP XML read by ViSP's own parser, the ViSP
// model fit against an analytic case, atomic writes, and the plots.
#include <humanpt/camera_calibration/camera_files.hpp>
#include <humanpt/camera_calibration/plots.hpp>
#include <humanpt/camera_calibration/psvs_files.hpp>

#include <gtest/gtest.h>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <visp3/core/vpCameraParameters.h>
#include <visp3/core/vpXmlParserCamera.h>

#include <filesystem>
#include <fstream>

namespace humanpt::calib {
namespace {

namespace fs = std::filesystem;

fs::path temp_dir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("humanpt_camfiles_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

CalibrationResult sample_result() {
  CalibrationResult r;
  r.camera.width = 800, r.camera.height = 600;
  r.camera.fx = 821.5, r.camera.fy = 816.25, r.camera.cx = 402.75, r.camera.cy = 297.5;
  r.camera.dist = {-0.28, 0.11, 0.0012, -0.0009, -0.02};
  r.sd = {0.1, 0.1, 0.2, 0.2, 1e-3, 1e-3, 1e-5, 1e-5, 1e-3};
  r.rms_px = 0.123;
  for (int i = 0; i < 3; ++i) {
    ViewResult v;
    v.name = "img" + std::to_string(i) + ".png";
    v.used = i != 1;
    v.reason = v.used ? "" : "RMS too large";
    v.rms_px = 0.1 + 0.01 * i;
    v.rvec = {0.1, 0.2, 0.3}, v.tvec_mm = {1, 2, 600};
    r.views.push_back(v);
  }
  r.residuals.push_back({0, 3, {100, 200}, {0.1f, -0.2f}});
  return r;
}

TEST(CameraFiles, OpenCvYamlHasTheSampleKeysAndReadsBack) {
  const fs::path d = temp_dir("yaml");
  const CalibrationResult r = sample_result();
  BoardSpec b;
  write_opencv_camera((d / "camera.yaml").string(), r, b);
  cv::FileStorage f((d / "camera.yaml").string(), cv::FileStorage::READ);
  ASSERT_TRUE(f.isOpened());
  EXPECT_EQ(int(f["image_width"]), 800);
  EXPECT_EQ(int(f["image_height"]), 600);
  cv::Mat K, D, per_view;
  f["camera_matrix"] >> K;
  f["distortion_coefficients"] >> D;
  f["per_view_reprojection_errors"] >> per_view;
  EXPECT_EQ(K.size(), cv::Size(3, 3));
  EXPECT_EQ(D.size(), cv::Size(5, 1));
  EXPECT_EQ(per_view.total(), 2u);  // used views only
  EXPECT_NEAR(double(f["avg_reprojection_error"]), 0.123, 1e-12);
  const CameraModel c = read_opencv_camera((d / "camera.yaml").string());
  EXPECT_DOUBLE_EQ(c.fx, 821.5);
  EXPECT_DOUBLE_EQ(c.cy, 297.5);
  EXPECT_DOUBLE_EQ(c.dist[4], -0.02);
  EXPECT_FALSE(fs::exists(d / "camera.yaml.tmp"));
}

TEST(CameraFiles, ReadingABadFileNamesTheFileAndKey) {
  const fs::path d = temp_dir("bad");
  std::ofstream(d / "c.yaml") << "%YAML:1.0\n---\nimage_width: 640\nimage_height: 480\ncamera_matrix: 3\n";
  try {
    read_opencv_camera((d / "c.yaml").string());
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("c.yaml"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("camera_matrix"), std::string::npos) << e.what();
  }
}

// Found by fuzz_files: a document whose root is not a map made OpenCV assert (cv::Exception) inside
// read_opencv_stereo, past every catch; a mistyped matrix size made it allocate 48 GB; a mistyped key made
// its parser throw std::length_error. Each reader now names the file and the key; non-finite and
// non-positive focal lengths are refused too.
TEST(CameraFiles, HostileFilesAreRefusedNamingTheFileAndKey) {
  const fs::path d = temp_dir("hostile");
  const std::string camera = "%YAML:1.0\n---\nimage_width: 640\nimage_height: 480\n"
                             "camera_matrix: !!opencv-matrix\n   rows: 3\n   cols: 3\n   dt: d\n   data: [ FX, 0., 320., 0., 600., 240., 0., 0., 1. ]\n"
                             "distortion_coefficients: !!opencv-matrix\n   rows: 1\n   cols: 5\n   dt: d\n   data: [ -0.1, 0.01, 0., 0., 0. ]\n";
  auto with = [&](const std::string& fx) { return camera.substr(0, camera.find("FX")) + fx + camera.substr(camera.find("FX") + 2); };
  struct Case {
    std::string text, key;
  };
  const std::vector<Case> cases = {{"%YAML:1.0\n---\n- 1\n- 2\n", "cannot read"},  // a sequence at the root
                                   {with(".nan"), "finite"},
                                   {with("-600."), "positive fx"},
                                   // fuzz_files: a mistyped cols made OpenCV allocate 48 GB; a stated size is checked first
                                   {[&] { std::string t = camera; t.replace(t.find("cols: 3"), 7, "cols:$3"); return t; }(), "camera_matrix"},
                                   {[&] { std::string t = camera; t.replace(t.find("rows: 3"), 7, "rows: 100000"); return t; }(), "at most 9 values"},
                                   // fuzz_files: a key written ":dt d" made OpenCV's parser throw std::length_error
                                   {[&] { std::string t = camera; t.replace(t.find("dt: d"), 5, ":dt d"); return t; }(), "not an OpenCV YAML/XML file"},
                                   // fuzz_files: OpenCV's XML parser faulted (SIGSEGV) on a NUL byte
                                   {[] { static const char t[] = "<?xml version=\"1.\0" "000\"?>\n<r<?x"; return std::string(t, sizeof t - 1); }(), "NUL byte"},
                                   // ... and on malformed XML without one: XML is not read
                                   {"<?xml version=\"1.0\"?>\n>48  <\n", "OpenCV XML file is not read"}};
  for (const auto& c : cases) {
    std::ofstream(d / "intrinsics.yml") << c.text;
    std::ofstream(d / "extrinsics.yml") << c.text;
    std::ofstream(d / "camera.yaml") << c.text;
    for (int reader = 0; reader < 2; ++reader) {
      try {
        if (reader == 0) read_opencv_camera((d / "camera.yaml").string());
        else read_opencv_stereo((d / "intrinsics.yml").string(), (d / "extrinsics.yml").string());
        if (reader == 0 || c.key == "cannot read") ADD_FAILURE() << "accepted: " << c.text;
      } catch (const std::runtime_error& e) {
        EXPECT_NE(std::string(e.what()).find(reader ? "intrinsics.yml" : "camera.yaml"), std::string::npos) << e.what();
        if (reader == 0 || c.key == "cannot read") EXPECT_NE(std::string(e.what()).find(c.key), std::string::npos) << e.what();
      }
    }
  }
}

TEST(CameraFiles, ViSPParsesBothModels) {
  const fs::path d = temp_dir("visp");
  const CalibrationResult r = sample_result();
  const VispModels m = fit_visp_models(r.camera);
  write_visp_camera((d / "camera.xml").string(), r.camera, m);
  vpXmlParserCamera parser;
  vpCameraParameters without, with;
  ASSERT_EQ(parser.parse(without, (d / "camera.xml").string(), "Camera", vpCameraParameters::perspectiveProjWithoutDistortion, 800, 600),
            vpXmlParserCamera::SEQUENCE_OK);
  ASSERT_EQ(parser.parse(with, (d / "camera.xml").string(), "Camera", vpCameraParameters::perspectiveProjWithDistortion, 800, 600),
            vpXmlParserCamera::SEQUENCE_OK);
  EXPECT_NEAR(without.get_px(), m.px, 1e-6);
  EXPECT_NEAR(without.get_v0(), m.v0, 1e-6);
  EXPECT_NEAR(with.get_px(), 821.5, 1e-9);
  EXPECT_NEAR(with.get_kud(), m.kud, 1e-9);
  EXPECT_NEAR(with.get_kdu(), m.kdu, 1e-9);
}

TEST(CameraFiles, ViSPFitIsExactForAPureK1Lens) {
  CameraModel c;
  c.width = 640, c.height = 480, c.fx = 700, c.fy = 690, c.cx = 320, c.cy = 240;
  c.dist = {-0.12, 0, 0, 0, 0};
  const VispModels m = fit_visp_models(c);
  EXPECT_NEAR(m.kud, -0.12, 1e-9);  // ViSP's kud model is OpenCV's k1 alone
  EXPECT_LT(m.max_error_kud_px, 1e-6);
  EXPECT_GT(m.max_error_without_px, 1.0);  // a pinhole cannot follow this lens
  EXPECT_LT(m.max_error_kdu_px, 2.0);      // kdu is an approximation of the inverse
}

TEST(CameraFiles, AtomicWriteFailsNamingTheFileAndLeavesNothing) {
  const std::string path = "/nonexistent_dir_humanpt/x.txt";
  try {
    write_file_atomic(path, "x");
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("x.txt"), std::string::npos);
  }
  EXPECT_FALSE(fs::exists(path));
}

TEST(Plots, WritesThreeReadablePngs) {
  const fs::path d = temp_dir("plots");
  const CalibrationResult r = sample_result();
  plot_view_rms((d / "rms.png").string(), r);
  plot_residuals((d / "res.png").string(), r);
  plot_distortion((d / "dist.png").string(), r.camera);
  for (const char* f : {"rms.png", "res.png", "dist.png"}) {
    const cv::Mat img = cv::imread((d / f).string());
    EXPECT_FALSE(img.empty()) << f;
  }
  EXPECT_THROW(plot_view_rms("/nonexistent_dir_humanpt/rms.png", r), std::runtime_error);
}

}  // namespace
}  // namespace humanpt::calib

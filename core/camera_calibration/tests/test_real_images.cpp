// Real photographs shipped by Debian packages: OpenCV's sample chessboards (opencv-doc: left01..14.jpg,
// 9 x 6 inner corners) and ViSP's circle grids (visp-images-data: grid36-01..04.pgm, 6 x 6 discs, 34 mm).
// Our pipeline against OpenCV's own (its calibration sample's detector, cornerSubPix, calibrateCamera) on the
// same images: fx, fy, cx, cy within max(0.5 %, 2 reported SD), RMS at most 5 % worse. SKIPPED without the
// packages (scripts/deps.sh installs them).
#include <humanpt/camera_calibration/board.hpp>
#include <humanpt/camera_calibration/zhang.hpp>

#include <gtest/gtest.h>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <cstdio>
#include <filesystem>

namespace humanpt::calib {
namespace {

namespace fs = std::filesystem;

const char* kOpenCvData = "/usr/share/doc/opencv-doc/examples/data";
const char* kVispCalib = "/usr/share/visp-images-data/ViSP-images/calibration";

struct OpenCvResult {
  cv::Mat K, D, sd;
  double rms = 0;
  std::vector<ViewObservation> views;  ///< the corners OpenCV's pipeline found
};

// OpenCV's reference: detection as its calibration sample does (cornerSubPix's half window `half_window`,
// 11 in the sample), then calibrateCamera with the same model.
OpenCvResult opencv_reference(const std::vector<std::string>& files, const BoardSpec& spec, cv::Size& size,
                              int half_window = 11) {
  std::vector<std::vector<cv::Point3f>> obj;
  std::vector<std::vector<cv::Point2f>> img;
  OpenCvResult r;
  for (const auto& f : files) {
    const cv::Mat g = cv::imread(f, cv::IMREAD_GRAYSCALE);
    size = g.size();
    std::vector<cv::Point2f> pts;
    bool ok = false;
    if (spec.kind == BoardKind::chessboard) {
      ok = cv::findChessboardCorners(g, {spec.cols, spec.rows}, pts,
                                     cv::CALIB_CB_ADAPTIVE_THRESH | cv::CALIB_CB_NORMALIZE_IMAGE);
      if (ok)
        cv::cornerSubPix(g, pts, {half_window, half_window}, {-1, -1},
                         {cv::TermCriteria::EPS + cv::TermCriteria::COUNT, 30, 0.0001});
    } else {
      ok = cv::findCirclesGrid(g, {spec.cols, spec.rows}, pts, cv::CALIB_CB_SYMMETRIC_GRID);
    }
    if (!ok) continue;
    obj.push_back(spec.object_points());
    img.push_back(pts);
    r.views.push_back({f, obj.back(), pts, ""});
  }
  std::vector<cv::Mat> rv, tv;
  cv::Mat sd_ext, per_view;
  r.rms = cv::calibrateCamera(obj, img, size, r.K, r.D, rv, tv, r.sd, sd_ext, per_view, 0);
  return r;
}

struct Fit {
  double v[4];
  double rms;
  const double* sd;
};

void print_fit(const char* who, const double* v, double rms) {
  std::printf("  %-28s fx %8.3f fy %8.3f cx %8.3f cy %8.3f  rms %.4f px\n", who, v[0], v[1], v[2], v[3], rms);
}

// (a) the solver: our calibration on OpenCV's own corners against calibrateCamera: within max(0.5 %, 2 SD)
// (they minimise the same cost, so far closer), RMS at most 5 % worse. (b) the whole pipeline (our detector
// too) against OpenCV's sample pipeline: printed, RMS at most 5 % worse, intrinsics within `pipeline_tol`
// (relative). (c) chessboards: against OpenCV's pipeline with a cornerSubPix window that fits these photographs'
// squares (half window 5, 11 x 11 px; the sample's 23 x 23 px reaches the next grid lines on their 21-30 px
// squares, docs/calibration.md): within max(0.5 %, 2 SD).
void compare(const std::vector<std::string>& files, const BoardSpec& spec, const char* label, double pipeline_tol) {
  cv::Size size;
  const OpenCvResult ref = opencv_reference(files, spec, size);
  const double theirs[4] = {ref.K.at<double>(0, 0), ref.K.at<double>(1, 1), ref.K.at<double>(0, 2), ref.K.at<double>(1, 2)};
  CalibrationOptions opt;
  opt.reject_rms_factor = opt.reject_point_factor = 1e9;  // the same views as OpenCV's
  const CalibrationResult same = calibrate_camera(ref.views, size, opt);
  const double mine_same[4] = {same.camera.fx, same.camera.fy, same.camera.cx, same.camera.cy};
  cv::Size s2;
  const auto views = detect_in_images(files, spec, s2);
  const CalibrationResult ours = calibrate_camera(views, size, opt);
  const double mine[4] = {ours.camera.fx, ours.camera.fy, ours.camera.cx, ours.camera.cy};
  std::printf("%s (%zu images):\n", label, files.size());
  print_fit("OpenCV sample pipeline", theirs, ref.rms);
  print_fit("ours on OpenCV's corners", mine_same, same.rms_px);
  print_fit("ours (our detector)", mine, ours.rms_px);
  std::printf("  ours: %d views used; SD fx %.3f fy %.3f cx %.3f cy %.3f\n", ours.used_views(), ours.sd[0], ours.sd[1],
              ours.sd[2], ours.sd[3]);
  for (int k = 0; k < 4; ++k) {
    const double tol = std::max(0.005 * theirs[k < 2 ? k : 0], 2 * std::max(same.sd[size_t(k)], ref.sd.at<double>(k)));
    EXPECT_NEAR(mine_same[k], theirs[k], tol) << label << " " << kParameterNames[size_t(k)];
    EXPECT_NEAR(mine[k], theirs[k], pipeline_tol * theirs[0]) << label << " pipeline " << kParameterNames[size_t(k)];
  }
  EXPECT_LE(same.rms_px, 1.05 * ref.rms) << label;
  EXPECT_LE(ours.rms_px, 1.05 * ref.rms) << label;
  if (spec.kind != BoardKind::chessboard) return;
  const OpenCvResult fitted = opencv_reference(files, spec, size, 5);
  const double f[4] = {fitted.K.at<double>(0, 0), fitted.K.at<double>(1, 1), fitted.K.at<double>(0, 2),
                       fitted.K.at<double>(1, 2)};
  print_fit("OpenCV, cornerSubPix 11 x 11", f, fitted.rms);
  for (int k = 0; k < 4; ++k) {
    const double tol = std::max(0.005 * f[k < 2 ? k : 0], 2 * std::max(ours.sd[size_t(k)], fitted.sd.at<double>(k)));
    EXPECT_NEAR(mine[k], f[k], tol) << label << " against OpenCV with the fitting window, " << kParameterNames[size_t(k)];
  }
  EXPECT_LE(ours.rms_px, 1.05 * fitted.rms) << label;
}

std::vector<std::string> existing(const std::string& dir, const std::string& prefix, const std::string& ext, int n) {
  std::vector<std::string> out;
  for (int i = 1; i <= n; ++i) {
    char name[64];
    std::snprintf(name, sizeof name, "%s%02d%s", prefix.c_str(), i, ext.c_str());
    if (fs::exists(fs::path(dir) / name)) out.push_back((fs::path(dir) / name).string());
  }
  return out;
}

TEST(RealImages, OpenCvSampleChessboardsMatchOpenCvsCalibration) {
  for (const char* side : {"left", "right"}) {
    const auto files = existing(kOpenCvData, side, ".jpg", 14);
    if (files.size() < 10) GTEST_SKIP() << "SKIPPED: OpenCV's sample images (package opencv-doc) not in " << kOpenCvData;
    BoardSpec spec;
    spec.kind = BoardKind::chessboard, spec.cols = 9, spec.rows = 6, spec.square_mm = 25;
    // The sample's 23 x 23 px cornerSubPix window is too large for these squares (RMS 0.41-0.46 px against
    // 0.18 px with a window that fits): its fx is 0.5-0.9 % above ours; the rendered truth says which is right
    // (docs/calibration.md). The sample pipeline is held to 1.2 %.
    compare(files, spec, side, 0.012);
  }
}

TEST(RealImages, VispCircleGridsMatchOpenCvsCalibration) {
  const auto files = existing(kVispCalib, "grid36-", ".pgm", 4);
  if (files.size() < 4) GTEST_SKIP() << "SKIPPED: ViSP's circle-grid images (package visp-images-data) not in " << kVispCalib;
  BoardSpec spec;
  spec.kind = BoardKind::circles, spec.cols = 6, spec.rows = 6, spec.square_mm = 34;
  compare(files, spec, "ViSP grid36", 0.005);
}

}  // namespace
}  // namespace humanpt::calib

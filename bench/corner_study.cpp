// bench_calibration corners: which chessboard corner pipeline is closest to the truth (docs/calibration.md).
//  1. Rendered chessboards (board_render: lens distortion, blur, noise): each pipeline's corner error against
//     the renderer's truth by tilt and blur: median, the mean error along the board's own axes (a bias), the
//     mean outward error from the board's centre (a scale bias) and the mean error in x, y (a pixel
//     convention offset).
//  2. Calibrations from rendered views with each pipeline: fx fy cx cy against truth, in two cameras: the
//     test camera (800 x 600) and a camera like the one of OpenCV's sample photographs (640 x 480, fx 536,
//     the photographs' lens and square size in px).
//  3. OpenCV's sample photographs (package opencv-doc; skipped without it): each pipeline's calibration, and
//     the squares' size in px (what the cornerSubPix window must fit inside).
#include "../core/camera_calibration/tests/board_scenes.hpp"

#include <humanpt/camera_calibration/zhang.hpp>

#include <CLI/CLI.hpp>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

using namespace humanpt;
using namespace humanpt::calib;
using namespace humanpt::calib::testing;

namespace {

struct Pipeline {
  const char* name;
  std::function<bool(const cv::Mat&, cv::Size, std::vector<cv::Point2f>&)> find;
};

bool classic(const cv::Mat& g, cv::Size size, std::vector<cv::Point2f>& pts, int half_window) {
  if (!cv::findChessboardCorners(g, size, pts, cv::CALIB_CB_ADAPTIVE_THRESH | cv::CALIB_CB_NORMALIZE_IMAGE)) return false;
  // OpenCV's calibration sample's criteria.
  cv::cornerSubPix(g, pts, {half_window, half_window}, {-1, -1},
                   {cv::TermCriteria::EPS + cv::TermCriteria::COUNT, 30, 0.0001});
  return true;
}

std::vector<Pipeline> pipelines() {
  return {
      {"SB accuracy (detect_board's before)",
       [](const cv::Mat& g, cv::Size s, std::vector<cv::Point2f>& p) {
         return cv::findChessboardCornersSB(g, s, p, cv::CALIB_CB_NORMALIZE_IMAGE | cv::CALIB_CB_EXHAUSTIVE |
                                                         cv::CALIB_CB_ACCURACY);
       }},
      {"classic + cornerSubPix 5 (11x11)", [](const cv::Mat& g, cv::Size s, std::vector<cv::Point2f>& p) { return classic(g, s, p, 5); }},
      {"classic + cornerSubPix 8 (17x17)", [](const cv::Mat& g, cv::Size s, std::vector<cv::Point2f>& p) { return classic(g, s, p, 8); }},
      {"classic + cornerSubPix 11 (23x23, sample)", [](const cv::Mat& g, cv::Size s, std::vector<cv::Point2f>& p) { return classic(g, s, p, 11); }},
      {"SB + cornerSubPix fitted window 0.5",
       [](const cv::Mat& g, cv::Size s, std::vector<cv::Point2f>& p) {
         if (!cv::findChessboardCornersSB(g, s, p, cv::CALIB_CB_NORMALIZE_IMAGE | cv::CALIB_CB_EXHAUSTIVE)) return false;
         refine_chessboard_corners(g, s.width, s.height, p, 0.5);
         return true;
       }},
      {"detect_board now (SB + fitted window 0.35)",
       [](const cv::Mat& g, cv::Size s, std::vector<cv::Point2f>& p) {
         BoardSpec spec;
         spec.kind = BoardKind::chessboard, spec.cols = s.width, spec.rows = s.height, spec.square_mm = 25;
         const BoardDetection d = detect_board(g, spec);
         p = d.image_px;
         return d.found;
       }},
  };
}

/// Corner errors of one detection against truth, matched under the identity or the half turn.
struct ErrorStats {
  std::vector<double> norm;
  double along_x = 0, along_y = 0, outward = 0, ex = 0, ey = 0;
  int n = 0;
  void add(const BoardSpec& s, const std::vector<cv::Point2f>& found, const std::vector<Vec2>& truth) {
    const auto e = corner_errors(s, found, truth);
    double sum_id = 0;
    for (size_t k = 0; k < found.size(); ++k) sum_id += std::hypot(found[k].x - truth[k].x(), found[k].y - truth[k].y());
    double sum_e = 0;
    for (double v : e) sum_e += v;
    std::vector<int> map(truth.size());
    if (sum_id <= sum_e + 1e-9) for (size_t k = 0; k < map.size(); ++k) map[k] = int(k);
    else map = half_turn(s);
    Vec2 centre = Vec2::Zero();
    for (const Vec2& t : truth) centre += t / double(truth.size());
    for (size_t k = 0; k < found.size(); ++k) {
      const int i = int(k) % s.cols, j = int(k) / s.cols;
      // The board's axes at this corner, in the image (from the true neighbours).
      auto at = [&](int a, int b) { return truth[size_t(b * s.cols + a)]; };
      const Vec2 ux = (at(std::min(i + 1, s.cols - 1), j) - at(std::max(i - 1, 0), j)).normalized();
      const Vec2 uy = (at(i, std::min(j + 1, s.rows - 1)) - at(i, std::max(j - 1, 0))).normalized();
      const Vec2& t = truth[size_t(map[k])];
      const Vec2 err(found[k].x - t.x(), found[k].y - t.y());
      // map[k] is the true index of detection k: board axes of that true corner.
      const int ti = map[k] % s.cols, tj = map[k] / s.cols;
      const Vec2 tx = (at(std::min(ti + 1, s.cols - 1), tj) - at(std::max(ti - 1, 0), tj)).normalized();
      const Vec2 ty = (at(ti, std::min(tj + 1, s.rows - 1)) - at(ti, std::max(tj - 1, 0))).normalized();
      (void)ux, (void)uy;
      norm.push_back(err.norm());
      along_x += err.dot(tx), along_y += err.dot(ty);
      const Vec2 out = t - centre;
      if (out.norm() > 1) outward += err.dot(out.normalized());
      ex += err.x(), ey += err.y();
      ++n;
    }
  }
  void print(const char* label, int tries, int found) const {
    if (!n) {
      std::printf("    %-44s found %2d/%2d\n", label, found, tries);
      return;
    }
    std::printf("    %-44s found %2d/%2d  median %.4f  bias along x %+.4f y %+.4f  outward %+.4f  mean dx %+.4f dy %+.4f px\n",
                label, found, tries, median(norm), along_x / n, along_y / n, outward / n, ex / n, ey / n);
  }
};

CameraModel model_of(const BoardCamera& c) {
  CameraModel m;
  m.width = c.width, m.height = c.height, m.fx = c.fx, m.fy = c.fy, m.cx = c.cx, m.cy = c.cy;
  for (size_t k = 0; k < 5; ++k) m.dist[k] = k < c.distortion.size() ? c.distortion[k] : 0.0;
  return m;
}

/// A camera like the one of OpenCV's sample photographs (left01-14: its own calibration of them).
BoardCamera photo_like_camera() {
  BoardCamera c;
  c.width = 640, c.height = 480;
  c.fx = 536, c.fy = 536, c.cx = 342.3, c.cy = 235.6;
  c.distortion = {-0.266, -0.039, 0.0018, -0.0003, 0.238};
  return c;
}

void corner_errors_by_condition(const std::vector<Pipeline>& ps) {
  BoardSpec s;
  s.kind = BoardKind::chessboard, s.cols = 9, s.rows = 6, s.square_mm = 25;
  const BoardPattern pat = pattern_of(s);
  const BoardCamera cam = test_camera();
  std::printf("1. corner error against the renderer's truth: 9 x 6 chessboard, 25 mm squares at 560 mm (~37 px),\n"
              "   the test camera (800 x 600, k1 -0.28), noise sigma 2; 4 poses per row (axes 0, 45, 90, 135 deg)\n");
  for (double blur : {0.5, 1.0, 1.5}) {
    for (double tilt : {0.0, 25.0, 45.0, 60.0}) {
      std::printf("  blur %.1f px, tilt %.0f deg:\n", blur, tilt);
      std::vector<BoardView> views;
      for (double axis : {0.0, 45.0, 90.0, 135.0}) {
        BoardRenderOptions o;
        o.blur_sigma_px = blur, o.noise_sigma = 2, o.seed = unsigned(1000 * blur + tilt + axis);
        views.push_back(render_board(pat, cam, board_pose(pat, Vec3(20, -10, 560), tilt, axis, 8), o));
      }
      for (const auto& p : ps) {
        ErrorStats st;
        int found = 0;
        for (const auto& v : views) {
          std::vector<cv::Point2f> pts;
          if (!p.find(v.image, {s.cols, s.rows}, pts)) continue;
          ++found;
          st.add(s, pts, v.feature_px);
        }
        st.print(p.name, int(views.size()), found);
      }
    }
  }
}

void rendered_calibrations(const std::vector<Pipeline>& ps, const BoardCamera& cam, double z_mm, double spread,
                           int seeds, int n_views, double blur, const char* label) {
  BoardSpec s;
  s.kind = BoardKind::chessboard, s.cols = 9, s.rows = 6, s.square_mm = 25;
  const CameraModel truth = model_of(cam);
  std::printf("\n2. calibrations from %d rendered chessboard views (%s), blur %.1f, noise 2, %d seeds: error against truth\n"
              "   (mean and largest |error| over the seeds), the RMS, and the median corner error\n", n_views, label, blur, seeds);
  std::printf("    %-44s %8s %8s %8s %8s %8s %8s %7s %7s %5s\n", "pipeline", "fx_%", "|fx|max", "fy_%", "cx_px", "cy_px",
              "|c|max", "rms", "corner", "views");
  std::vector<std::vector<RenderedView>> sets;
  for (int seed = 1; seed <= seeds; ++seed) {
    BoardRenderOptions ro;
    ro.blur_sigma_px = blur, ro.noise_sigma = 2, ro.seed = unsigned(seed);
    sets.push_back(calibration_views(s, cam, n_views, ro, unsigned(300 + seed), z_mm, spread));
  }
  for (const auto& p : ps) {
    double fx = 0, fy = 0, cx = 0, cy = 0, fmax = 0, cmax = 0, rms = 0;
    std::vector<double> corner;
    int done = 0, used = 0;
    for (const auto& set : sets) {
      std::vector<ViewObservation> obs;
      for (size_t i = 0; i < set.size(); ++i) {
        std::vector<cv::Point2f> pts;
        if (!p.find(set[i].view.image, {s.cols, s.rows}, pts)) continue;
        const auto e = corner_errors(s, pts, set[i].view.feature_px);
        corner.insert(corner.end(), e.begin(), e.end());
        obs.push_back({"v" + std::to_string(i), s.object_points(), pts, ""});
      }
      try {
        const CalibrationResult r = calibrate_camera(obs, cv::Size(cam.width, cam.height));
        const double dfx = 100 * (r.camera.fx / truth.fx - 1), dfy = 100 * (r.camera.fy / truth.fy - 1);
        fx += dfx, fy += dfy, cx += r.camera.cx - truth.cx, cy += r.camera.cy - truth.cy, rms += r.rms_px;
        fmax = std::max({fmax, std::abs(dfx), std::abs(dfy)});
        cmax = std::max({cmax, std::abs(r.camera.cx - truth.cx), std::abs(r.camera.cy - truth.cy)});
        used += r.used_views();
        ++done;
      } catch (const std::exception& e) {
        std::printf("    %-44s calibration failed: %s\n", p.name, e.what());
      }
    }
    if (!done) continue;
    std::printf("    %-44s %+8.3f %8.3f %+8.3f %+8.3f %+8.3f %8.3f %7.3f %7.4f %5.1f\n", p.name, fx / done, fmax, fy / done,
                cx / done, cy / done, cmax, rms / done, median(corner), double(used) / done);
  }
}

void photographs(const std::vector<Pipeline>& ps) {
  const std::string dir = "/usr/share/doc/opencv-doc/examples/data";
  BoardSpec s;
  s.kind = BoardKind::chessboard, s.cols = 9, s.rows = 6, s.square_mm = 25;
  for (const char* side : {"left", "right"}) {
    std::vector<std::string> files;
    for (int i = 1; i <= 14; ++i) {
      char name[32];
      std::snprintf(name, sizeof name, "/%s%02d.jpg", side, i);
      if (std::filesystem::exists(dir + name)) files.push_back(dir + name);
    }
    if (files.size() < 10) {
      std::printf("\n3. SKIPPED: OpenCV's sample photographs (package opencv-doc) not in %s\n", dir.c_str());
      return;
    }
    std::printf("\n3. OpenCV's sample photographs %s01-14 (%zu images), each pipeline then the same solver (ours)\n",
                side, files.size());
    std::vector<cv::Mat> imgs;
    for (const auto& f : files) imgs.push_back(cv::imread(f, cv::IMREAD_GRAYSCALE));
    bool printed_size = false;
    for (const auto& p : ps) {
      std::vector<ViewObservation> obs;
      std::vector<double> square_px;
      for (size_t i = 0; i < imgs.size(); ++i) {
        std::vector<cv::Point2f> pts;
        if (!p.find(imgs[i], {s.cols, s.rows}, pts)) continue;
        obs.push_back({files[i], s.object_points(), pts, ""});
        std::vector<double> d;
        for (int j = 0; j < s.rows; ++j)
          for (int k = 0; k + 1 < s.cols; ++k) d.push_back(cv::norm(pts[size_t(j * s.cols + k + 1)] - pts[size_t(j * s.cols + k)]));
        std::sort(d.begin(), d.end());
        square_px.push_back(d.front());
      }
      if (!printed_size && !square_px.empty()) {
        std::sort(square_px.begin(), square_px.end());
        std::printf("    smallest square side per image, px: min %.1f, median %.1f\n", square_px.front(),
                    square_px[square_px.size() / 2]);
        printed_size = true;
      }
      CalibrationOptions opt;
      opt.reject_rms_factor = opt.reject_point_factor = 1e9;  // the same views for every pipeline
      try {
        const CalibrationResult r = calibrate_camera(obs, imgs[0].size(), opt);
        std::printf("    %-44s fx %8.3f fy %8.3f cx %8.3f cy %8.3f (SD %.2f %.2f %.2f %.2f)  rms %.4f px, %d views\n",
                    p.name, r.camera.fx, r.camera.fy, r.camera.cx, r.camera.cy, r.sd[0], r.sd[1], r.sd[2], r.sd[3],
                    r.rms_px, r.used_views());
      } catch (const std::exception& e) {
        std::printf("    %-44s calibration failed: %s\n", p.name, e.what());
      }
    }
  }
}

}  // namespace

int run_corner_study(int argc, char** argv) {
  CLI::App app{"bench_calibration corners: chessboard corner pipelines against rendered truth and on photographs"};
  int seeds = 6, views = 20;
  std::string parts = "123";
  app.add_option("--seeds", seeds, "calibrations per camera in part 2");
  app.add_option("--views", views, "views per calibration");
  app.add_option("--parts", parts, "which parts to run (1 corner errors, 2 rendered calibrations, 3 photographs, 4 part 2 for the photographs' camera only)");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  }
  const auto ps = pipelines();
  std::setvbuf(stdout, nullptr, _IOLBF, 0);  // progress shows in a redirected log
  if (parts.find('1') != std::string::npos) corner_errors_by_condition(ps);
  if (parts.find('2') != std::string::npos)
    rendered_calibrations(ps, test_camera(), 560, 0.6, seeds, views, 1.0, "the test camera, 800 x 600, squares ~37 px");
  if (parts.find('2') != std::string::npos || parts.find('4') != std::string::npos) {
  // The photographs' board: smallest squares ~20 px, typical ~27 px (part 3 prints them): 25 mm at ~480 mm.
  // findChessboardCornersSB with CALIB_CB_ACCURACY takes seconds per image on a loaded machine: left out here.
  const std::vector<Pipeline> fast(ps.begin() + 1, ps.end());
  for (double blur : {1.0, 1.5})
    rendered_calibrations(fast, photo_like_camera(), 480, 0.5, seeds, views, blur,
                        "a camera like the photographs', 640 x 480, fx 536, squares ~25 px");
  }
  if (parts.find('3') != std::string::npos) photographs(ps);
  return 0;
}

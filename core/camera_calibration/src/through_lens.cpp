// Board detection through a known lens and the second detection pass of the calibrations (through_lens.hpp).
#include <humanpt/camera_calibration/through_lens.hpp>

#include <opencv2/calib3d.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace humanpt::calib {
namespace {

bool has_lens(const CameraModel& c) {
  for (double k : c.dist)
    if (k != 0) return true;
  return false;
}

cv::Mat read_grey(const std::string& file) {
  try {
    return cv::imread(file, cv::IMREAD_GRAYSCALE);
  } catch (const cv::Exception&) {
    return {};
  }
}

// The ideal pinhole's canvas: the image border's rays, projected without the lens, bound it. A barrel lens
// pushes the image's corners beyond the same-size canvas (by 37-49 px in the test camera), and the corner
// views are the ones a calibration needs most; the canvas is capped at twice the image each way.
cv::Rect ideal_canvas(const CameraModel& c, cv::Size size) {
  double lo_u = 0, hi_u = size.width - 1, lo_v = 0, hi_v = size.height - 1;
  const int n = 32;
  for (int k = 0; k <= n; ++k) {
    const double u = (size.width - 1) * double(k) / n, v = (size.height - 1) * double(k) / n;
    for (const cv::Point2d& px : {cv::Point2d(u, 0), cv::Point2d(u, size.height - 1), cv::Point2d(0, v), cv::Point2d(size.width - 1, v)}) {
      const std::optional<cv::Point2d> ray = c.unproject_valid(px);
      if (!ray) continue;  // beyond a fold of the lens: no ray to bound the canvas with
      const cv::Point2d r = *ray;
      const double iu = c.cx + c.fx * r.x, iv = c.cy + c.fy * r.y;
      if (!std::isfinite(iu) || !std::isfinite(iv)) continue;
      lo_u = std::min(lo_u, iu), hi_u = std::max(hi_u, iu), lo_v = std::min(lo_v, iv), hi_v = std::max(hi_v, iv);
    }
  }
  lo_u = std::max(lo_u, -0.5 * size.width), lo_v = std::max(lo_v, -0.5 * size.height);
  hi_u = std::min(hi_u, 1.5 * size.width), hi_v = std::min(hi_v, 1.5 * size.height);
  const int x0 = int(std::floor(lo_u)), y0 = int(std::floor(lo_v));
  return {x0, y0, int(std::ceil(hi_u)) - x0 + 1, int(std::ceil(hi_v)) - y0 + 1};
}

}  // namespace

BoardDetection detect_board_through_lens(const cv::Mat& grey, const BoardSpec& spec, const CameraModel& camera) {
  if (!has_lens(camera)) return detect_board(grey, spec);
  if (camera.width > 0 && (grey.cols != camera.width || grey.rows != camera.height))
    throw std::invalid_argument("detect_board_through_lens: the image is " + std::to_string(grey.cols) + " x " + std::to_string(grey.rows) +
                                ", the camera " + std::to_string(camera.width) + " x " + std::to_string(camera.height));
  const cv::Rect canvas = ideal_canvas(camera, grey.size());
  const double icx = camera.cx - canvas.x, icy = camera.cy - canvas.y;  // the principal point on the canvas
  const cv::Matx33d K(camera.fx, 0, camera.cx, 0, camera.fy, camera.cy, 0, 0, 1);
  const cv::Matx33d K_ideal(camera.fx, 0, icx, 0, camera.fy, icy, 0, 0, 1);
  const cv::Mat D = (cv::Mat_<double>(1, 5) << camera.dist[0], camera.dist[1], camera.dist[2], camera.dist[3], camera.dist[4]);
  cv::Mat map_x, map_y, ideal;
  cv::initUndistortRectifyMap(K, D, cv::Matx33d::eye(), K_ideal, canvas.size(), CV_32FC1, map_x, map_y);
  // Lanczos (8 x 8): its kernel is symmetric, so a straight edge is not moved, and it smooths the least:
  // on rendered boards the corners' residual was 0.016 px with it, 0.027 px bicubic (0.014 px unremapped).
  // The border is replicated: a constant would draw an edge where the lens's field ends.
  cv::remap(grey, ideal, map_x, map_y, cv::INTER_LANCZOS4, cv::BORDER_REPLICATE);
  BoardDetection d = detect_board(ideal, spec);
  if (!d.found) return d;
  for (cv::Point2f& p : d.image_px) {
    const cv::Point2d m = camera.project_normalised((p.x - icx) / camera.fx, (p.y - icy) / camera.fy);
    p = cv::Point2f(float(m.x), float(m.y));
  }
  return d;
}

std::vector<ViewObservation> detect_in_images_through_lens(const std::vector<std::string>& files, const BoardSpec& board,
                                                           const CameraModel& camera) {
  std::vector<ViewObservation> out;
  for (const auto& file : files) {
    ViewObservation v;
    v.name = file;
    const cv::Mat grey = read_grey(file);
    if (grey.empty()) {
      v.problem = "cannot read the image";
    } else if (camera.width > 0 && (grey.cols != camera.width || grey.rows != camera.height)) {
      v.problem = "size " + std::to_string(grey.cols) + " x " + std::to_string(grey.rows) + " is not the camera's (" +
                  std::to_string(camera.width) + " x " + std::to_string(camera.height) + ")";
    } else {
      const BoardDetection d = detect_board_through_lens(grey, board, camera);
      if (d.found) v.object_mm = board.object_points(), v.image_px = d.image_px;
      else v.problem = "board not found: " + d.reason;
    }
    out.push_back(std::move(v));
  }
  return out;
}

std::vector<ViewObservation> redetect_through_lens(const std::vector<ViewObservation>& views, const ViewImage& image,
                                                   const BoardSpec& spec, const CameraModel& camera, int* kept_first,
                                                   int* found_again) {
  std::vector<ViewObservation> out = views;
  int kept = 0, again = 0;
  for (std::size_t i = 0; i < out.size(); ++i) {
    ViewObservation& v = out[i];
    const bool had = v.problem.empty() && !v.image_px.empty();
    // Only a view whose board was looked for and not found may gain it; an unreadable or odd-sized one stays out.
    if (!had && v.problem.rfind("board not found", 0) != 0) continue;
    const cv::Mat grey = image(i);
    if (grey.empty() || grey.cols != camera.width || grey.rows != camera.height) continue;
    const BoardDetection d = detect_board_through_lens(grey, spec, camera);
    if (d.found) {
      v.object_mm = spec.object_points(), v.image_px = d.image_px, v.problem.clear();
      again += !had;
    } else {
      kept += had;
    }
  }
  if (kept_first) *kept_first = kept;
  if (found_again) *found_again = again;
  return out;
}

CalibrationResult calibrate_camera_through_lens(std::vector<ViewObservation>& views, const ViewImage& image,
                                                const BoardSpec& spec, cv::Size image_size, const CalibrationOptions& options,
                                                const LensPassOptions& passes, LensPassSummary* summary) {
  CalibrationResult r = calibrate_camera(views, image_size, options);
  LensPassSummary s;
  s.first = r;
  for (int pass = 0; pass < passes.max_passes; ++pass) {
    std::vector<ViewObservation> again = redetect_through_lens(views, image, spec, r.camera, &s.kept_first, &s.found_again);
    CalibrationResult next = calibrate_camera(again, image_size, options);
    s.change_px.push_back(max_projection_difference_px(r.camera, next.camera));
    ++s.passes;
    r = std::move(next), views = std::move(again);
    if (s.change_px.back() < passes.converged_px) break;
  }
  if (summary) *summary = std::move(s);
  return r;
}

StereoResult calibrate_stereo_through_lens(std::vector<ViewObservation>& right, std::vector<ViewObservation>& left,
                                           const ViewImage& right_image, const ViewImage& left_image, const BoardSpec& spec,
                                           cv::Size image_size, const CalibrationOptions& options,
                                           const LensPassOptions& passes, LensPassSummary* summary) {
  StereoResult s = calibrate_stereo(right, left, image_size, options);
  LensPassSummary sum;
  sum.first = s.right;
  for (int pass = 0; pass < passes.max_passes; ++pass) {
    int kept_r = 0, kept_l = 0, again_r = 0, again_l = 0;
    std::vector<ViewObservation> r2 = redetect_through_lens(right, right_image, spec, s.right.camera, &kept_r, &again_r);
    std::vector<ViewObservation> l2 = redetect_through_lens(left, left_image, spec, s.left.camera, &kept_l, &again_l);
    StereoResult next = calibrate_stereo(r2, l2, image_size, options);
    sum.change_px.push_back(std::max(max_projection_difference_px(s.right.camera, next.right.camera),
                                     max_projection_difference_px(s.left.camera, next.left.camera)));
    sum.kept_first = kept_r + kept_l, sum.found_again = again_r + again_l;
    ++sum.passes;
    s = std::move(next), right = std::move(r2), left = std::move(l2);
    if (sum.change_px.back() < passes.converged_px) break;
  }
  if (summary) *summary = std::move(sum);
  return s;
}

ViewImage image_files(const std::vector<ViewObservation>& views) {
  std::vector<std::string> names;
  for (const auto& v : views) names.push_back(v.name);
  return [names](std::size_t i) { return i < names.size() ? read_grey(names[i]) : cv::Mat(); };
}

}  // namespace humanpt::calib

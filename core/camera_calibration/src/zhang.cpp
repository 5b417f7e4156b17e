// Zhang's calibration (OpenCV's closed form and first LM) refined with Ceres, with the covariance of the
// intrinsics, outlier views rejected, and the two-halves cross-validation.
#include <humanpt/camera_calibration/zhang.hpp>

#include "median.hpp"

#include <ceres/ceres.h>
#include <ceres/rotation.h>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <humanpt/camera_calibration/board.hpp>

#include <algorithm>
#include <cmath>
#include <sstream>

namespace humanpt::calib {
namespace {

// Residual of one point: observed - projected, px. Parameters: fx fy cx cy k1 k2 p1 p2 k3; pose rvec, t.
struct PointResidual {
  PointResidual(const cv::Point3f& X, const cv::Point2f& x) : X_{X.x, X.y, X.z}, u_(x.x), v_(x.y) {}
  template <typename T>
  bool operator()(const T* in, const T* pose, T* r) const {
    const T Xb[3] = {T(X_[0]), T(X_[1]), T(X_[2])};
    T p[3];
    ceres::AngleAxisRotatePoint(pose, Xb, p);
    p[0] += pose[3], p[1] += pose[4], p[2] += pose[5];
    const T x = p[0] / p[2], y = p[1] / p[2];
    const T r2 = x * x + y * y;
    const T radial = T(1) + in[4] * r2 + in[5] * r2 * r2 + in[8] * r2 * r2 * r2;
    const T xd = x * radial + T(2) * in[6] * x * y + in[7] * (r2 + T(2) * x * x);
    const T yd = y * radial + in[6] * (r2 + T(2) * y * y) + T(2) * in[7] * x * y;
    r[0] = T(u_) - (in[0] * xd + in[2]);
    r[1] = T(v_) - (in[1] * yd + in[3]);
    return true;
  }
  double X_[3], u_, v_;
};

struct Solve {
  CameraModel cam;
  std::array<double, 9> sd{};
  std::array<double, 81> covariance{};
  std::vector<std::array<double, 6>> poses;
  double sigma = 0;
  bool covariance_ok = false;
};

Solve refine(const std::vector<const ViewObservation*>& views, cv::Size size) {
  std::vector<std::vector<cv::Point3f>> obj;
  std::vector<std::vector<cv::Point2f>> img;
  for (const auto* v : views) obj.push_back(v->object_mm), img.push_back(v->image_px);
  cv::Mat K, D;
  std::vector<cv::Mat> rvecs, tvecs;
  cv::calibrateCamera(obj, img, size, K, D, rvecs, tvecs, 0);  // Zhang's initialisation + OpenCV's LM

  Solve s;
  std::array<double, 9> in{K.at<double>(0, 0), K.at<double>(1, 1), K.at<double>(0, 2), K.at<double>(1, 2),
                           D.at<double>(0), D.at<double>(1), D.at<double>(2), D.at<double>(3), D.at<double>(4)};
  s.poses.resize(views.size());
  ceres::Problem problem;
  int n_points = 0;
  for (size_t i = 0; i < views.size(); ++i) {
    for (int k = 0; k < 3; ++k) s.poses[i][k] = rvecs[i].at<double>(k), s.poses[i][3 + k] = tvecs[i].at<double>(k);
    for (size_t j = 0; j < views[i]->object_mm.size(); ++j, ++n_points)
      problem.AddResidualBlock(new ceres::AutoDiffCostFunction<PointResidual, 2, 9, 6>(
                                   new PointResidual(views[i]->object_mm[j], views[i]->image_px[j])),
                               nullptr, in.data(), s.poses[i].data());
  }
  ceres::Solver::Options opt;
  opt.linear_solver_type = ceres::DENSE_SCHUR;
  opt.max_num_iterations = 100;
  opt.function_tolerance = 1e-12;
  opt.parameter_tolerance = 1e-12;
  opt.gradient_tolerance = 1e-12;
  ceres::Solver::Summary summary;
  ceres::Solve(opt, &problem, &summary);

  const int dof = 2 * n_points - 9 - 6 * int(views.size());
  s.sigma = dof > 0 ? std::sqrt(2.0 * summary.final_cost / dof) : 0.0;
  ceres::Covariance::Options copt;
  copt.algorithm_type = ceres::DENSE_SVD;
  ceres::Covariance cov(copt);
  std::vector<std::pair<const double*, const double*>> blocks{{in.data(), in.data()}};
  if (cov.Compute(blocks, &problem)) {
    double c[81];
    cov.GetCovarianceBlock(in.data(), in.data(), c);
    // Ceres's covariance assumes unit residual variance: scale by the estimated one.
    for (int k = 0; k < 9; ++k) s.sd[size_t(k)] = s.sigma * std::sqrt(std::max(0.0, c[k * 9 + k]));
    for (int k = 0; k < 81; ++k) s.covariance[size_t(k)] = s.sigma * s.sigma * c[k];
    s.covariance_ok = true;
  }
  s.cam.width = size.width, s.cam.height = size.height;
  s.cam.fx = in[0], s.cam.fy = in[1], s.cam.cx = in[2], s.cam.cy = in[3];
  for (int k = 0; k < 5; ++k) s.cam.dist[size_t(k)] = in[size_t(4 + k)];
  return s;
}

cv::Point2f project(const CameraModel& c, const double* pose, const cv::Point3f& X) {
  const double Xb[3] = {X.x, X.y, X.z};
  double p[3];
  ceres::AngleAxisRotatePoint(pose, Xb, p);
  p[0] += pose[3], p[1] += pose[4], p[2] += pose[5];
  const cv::Point2d q = c.project_normalised(p[0] / p[2], p[1] / p[2]);
  return {float(q.x), float(q.y)};
}

// Observed minus projected, px, for every point of the view.
std::vector<cv::Point2f> residuals_of(const CameraModel& c, const double* pose, const ViewObservation& v) {
  std::vector<cv::Point2f> d;
  for (size_t j = 0; j < v.object_mm.size(); ++j) d.push_back(v.image_px[j] - project(c, pose, v.object_mm[j]));
  return d;
}

double rms_of(const std::vector<cv::Point2f>& d) {
  double sum = 0;
  for (const auto& p : d) sum += p.x * p.x + p.y * p.y;
  return std::sqrt(sum / std::max<size_t>(1, d.size()));
}

// 1.4826 x the median absolute residual coordinate over every point of the views: the residuals' SD, robust
// to the outliers it is there to find.
double robust_sd(const std::vector<std::vector<cv::Point2f>>& residuals) {
  std::vector<double> a;
  for (const auto& view : residuals)
    for (const auto& d : view) a.push_back(std::abs(d.x)), a.push_back(std::abs(d.y));
  if (a.empty()) return 0;
  std::nth_element(a.begin(), a.begin() + long(a.size() / 2), a.end());
  return 1.4826 * a[a.size() / 2];
}

double view_rms(const CameraModel& c, const double* pose, const ViewObservation& v) {
  return rms_of(residuals_of(c, pose, v));
}

// Pose of a view the calibration did not use, with the final model (so that its RMS can be reported).
bool pose_of(const CameraModel& c, const ViewObservation& v, std::array<double, 6>& pose) {
  const cv::Matx33d K(c.fx, 0, c.cx, 0, c.fy, c.cy, 0, 0, 1);
  cv::Vec3d r, t;
  if (!cv::solvePnP(v.object_mm, v.image_px, K, std::vector<double>(c.dist.begin(), c.dist.end()), r, t)) return false;
  for (int k = 0; k < 3; ++k) pose[size_t(k)] = r[k], pose[size_t(3 + k)] = t[k];
  return true;
}

}  // namespace

std::vector<ViewObservation> detect_in_images(const std::vector<std::string>& files, const BoardSpec& board,
                                              cv::Size& size) {
  std::vector<ViewObservation> out;
  size = cv::Size();
  for (const auto& file : files) {
    ViewObservation v;
    v.name = file;
    cv::Mat grey;
    try {
      grey = cv::imread(file, cv::IMREAD_GRAYSCALE);
    } catch (const cv::Exception&) {
      grey.release();
    }
    if (grey.empty()) {
      v.problem = "cannot read the image";
    } else if (size.area() && grey.size() != size) {
      v.problem = "size " + std::to_string(grey.cols) + " x " + std::to_string(grey.rows) + " differs from the first image's";
    } else {
      if (!size.area()) size = grey.size();
      const BoardDetection d = detect_board(grey, board);
      if (d.found) v.object_mm = board.object_points(), v.image_px = d.image_px;
      else v.problem = "board not found: " + d.reason;
    }
    out.push_back(std::move(v));
  }
  return out;
}

int CalibrationResult::used_views() const {
  return int(std::count_if(views.begin(), views.end(), [](const ViewResult& v) { return v.used; }));
}

std::string pose_advice(const std::vector<ViewObservation>& views, cv::Size size) {
  int cells[3][3] = {};
  int tilted_x = 0, tilted_y = 0;
  for (const auto& v : views) {
    if (v.image_px.size() < 4) continue;
    for (const auto& p : v.image_px) {
      const int i = std::clamp(int(3 * p.x / size.width), 0, 2), j = std::clamp(int(3 * p.y / size.height), 0, 2);
      ++cells[j][i];
    }
    // Foreshortening of the board's outline: the spread of the points' x (y) in its top and bottom (left and
    // right) halves differs when the board is tilted about the image's x (y) axis.
    cv::Rect2f box = cv::boundingRect(v.image_px);
    double top = 0, bottom = 0, left = 0, right = 0;
    float tx0 = 1e9f, tx1 = -1e9f, bx0 = 1e9f, bx1 = -1e9f, ly0 = 1e9f, ly1 = -1e9f, ry0 = 1e9f, ry1 = -1e9f;
    for (const auto& p : v.image_px) {
      if (p.y < box.y + box.height / 2) tx0 = std::min(tx0, p.x), tx1 = std::max(tx1, p.x);
      else bx0 = std::min(bx0, p.x), bx1 = std::max(bx1, p.x);
      if (p.x < box.x + box.width / 2) ly0 = std::min(ly0, p.y), ly1 = std::max(ly1, p.y);
      else ry0 = std::min(ry0, p.y), ry1 = std::max(ry1, p.y);
    }
    top = tx1 - tx0, bottom = bx1 - bx0, left = ly1 - ly0, right = ry1 - ry0;
    if (top > 0 && bottom > 0 && std::abs(std::log(top / bottom)) > 0.12) ++tilted_x;
    if (left > 0 && right > 0 && std::abs(std::log(left / right)) > 0.12) ++tilted_y;
  }
  static const char* names[3][3] = {{"top left", "top", "top right"}, {"left", "centre", "right"},
                                    {"bottom left", "bottom", "bottom right"}};
  std::ostringstream os;
  std::string empty;
  for (int j = 0; j < 3; ++j)
    for (int i = 0; i < 3; ++i)
      if (!cells[j][i]) empty += std::string(empty.empty() ? "" : ", ") + names[j][i];
  if (!empty.empty()) os << "board points in the image's " << empty << " (none there yet); ";
  if (tilted_x < 2) os << "views with the board tilted 30-45 deg about its horizontal axis (" << tilted_x << " so far); ";
  if (tilted_y < 2) os << "views with the board tilted 30-45 deg about its vertical axis (" << tilted_y << " so far); ";
  std::string s = os.str();
  if (s.empty()) return "more views of the same kinds: tilted about both axes, covering the whole image";
  return s.substr(0, s.size() - 2);
}

CalibrationResult calibrate_camera(const std::vector<ViewObservation>& views, cv::Size size,
                                   const CalibrationOptions& options) {
  if (size.width <= 0 || size.height <= 0) throw std::invalid_argument("calibrate_camera: empty image size");
  CalibrationResult res;
  res.views.resize(views.size());
  std::vector<size_t> usable;
  for (size_t i = 0; i < views.size(); ++i) {
    res.views[i].name = views[i].name;
    if (views[i].object_mm.size() != views[i].image_px.size())
      throw std::invalid_argument("calibrate_camera: view " + views[i].name + ": object and image point counts differ");
    if (!views[i].problem.empty()) res.views[i].reason = views[i].problem;
    else if (views[i].object_mm.size() < 6) res.views[i].reason = "fewer than 6 board points";
    else usable.push_back(i);
  }
  // The views as calibrated: a point left out as an outlier is erased here; `original` maps each remaining
  // point back to its index in the caller's view.
  std::vector<ViewObservation> work = views;
  std::vector<std::vector<int>> original(views.size());
  for (size_t i = 0; i < views.size(); ++i)
    for (size_t j = 0; j < views[i].object_mm.size(); ++j) original[i].push_back(int(j));
  Solve s;
  for (int round = 0;; ++round) {
    if (int(usable.size()) < options.min_views) {
      std::vector<ViewObservation> u;
      for (size_t i : usable) u.push_back(views[i]);
      std::ostringstream os;
      os << usable.size() << " usable view" << (usable.size() == 1 ? "" : "s") << ", at least " << options.min_views
         << " needed; capture " << pose_advice(u, size);
      throw TooFewViews(os.str(), int(usable.size()));
    }
    std::vector<const ViewObservation*> vs;
    for (size_t i : usable) vs.push_back(&work[i]);
    s = refine(vs, size);
    if (round >= 3) break;  // what is left after three rounds stays
    // Each point's residual once: the views' RMS, the robust SD and the far points all come from it.
    std::vector<std::vector<cv::Point2f>> resid;
    std::vector<double> rms;
    for (size_t k = 0; k < usable.size(); ++k) {
      resid.push_back(residuals_of(s.cam, s.poses[k].data(), work[usable[k]]));
      rms.push_back(rms_of(resid.back()));
    }
    const double limit = std::max(options.reject_rms_min_px, options.reject_rms_factor * median_of(rms));
    const double sd_px = robust_sd(resid);
    const double point_limit = std::max(options.reject_point_min_px, options.reject_point_factor * sd_px);
    std::vector<size_t> keep;
    bool changed = false;
    for (size_t k = 0; k < usable.size(); ++k) {
      const size_t i = usable[k];
      ViewObservation& v = work[i];
      std::ostringstream os;
      os.precision(3);
      if (rms[k] > limit) {
        os << "RMS " << rms[k] << " px above the limit " << limit << " px (" << options.reject_rms_factor
           << " x the median view RMS): a misdetection, motion blur or a bent board";
        res.views[i].reason = os.str();
        changed = true;
        continue;
      }
      std::vector<size_t> far;
      for (size_t j = 0; j < resid[k].size(); ++j)
        if (std::hypot(resid[k][j].x, resid[k][j].y) > point_limit) far.push_back(j);
      // A few points far off: misfound corners, left out. Many: the board itself was misfound.
      const size_t most = std::max<size_t>(2, v.object_mm.size() / 10);
      if (far.size() > most || v.object_mm.size() - far.size() < 6) {
        os << far.size() << " of its " << v.object_mm.size() << " points are further than " << point_limit
           << " px from the model (" << options.reject_point_factor << " x the residuals' robust SD " << sd_px
           << " px): a misfound board";
        res.views[i].reason = os.str();
        changed = true;
        continue;
      }
      for (auto it = far.rbegin(); it != far.rend(); ++it) {
        res.views[i].left_out.push_back(original[i][*it]);
        v.object_mm.erase(v.object_mm.begin() + long(*it));
        v.image_px.erase(v.image_px.begin() + long(*it));
        original[i].erase(original[i].begin() + long(*it));
        changed = true;
      }
      keep.push_back(i);
    }
    if (!changed) break;
    usable = keep;
  }
  for (auto& vr : res.views) std::sort(vr.left_out.begin(), vr.left_out.end());
  res.camera = s.cam;
  res.sd = s.sd;
  res.covariance = s.covariance;
  res.sigma_px = s.sigma;
  double sum = 0;
  int n = 0;
  for (size_t k = 0; k < usable.size(); ++k) {
    ViewResult& vr = res.views[usable[k]];
    const ViewObservation& v = work[usable[k]];
    vr.used = true;
    vr.rms_px = view_rms(s.cam, s.poses[k].data(), v);
    vr.rvec = cv::Vec3d(s.poses[k][0], s.poses[k][1], s.poses[k][2]);
    vr.tvec_mm = cv::Vec3d(s.poses[k][3], s.poses[k][4], s.poses[k][5]);
    for (size_t j = 0; j < v.object_mm.size(); ++j) {
      const cv::Point2f d = v.image_px[j] - project(s.cam, s.poses[k].data(), v.object_mm[j]);
      res.residuals.push_back({int(usable[k]), original[usable[k]][j], v.image_px[j], d});
      sum += d.x * d.x + d.y * d.y, ++n;
    }
  }
  res.rms_px = std::sqrt(sum / std::max(1, n));
  for (size_t i = 0; i < views.size(); ++i) {
    ViewResult& vr = res.views[i];
    std::array<double, 6> pose;
    if (vr.used || views[i].object_mm.size() < 6 || !pose_of(res.camera, views[i], pose)) continue;
    vr.rms_px = view_rms(res.camera, pose.data(), views[i]);
    vr.rvec = cv::Vec3d(pose[0], pose[1], pose[2]);
    vr.tvec_mm = cv::Vec3d(pose[3], pose[4], pose[5]);
  }
  return res;
}

CrossValidation cross_validate(const std::vector<ViewObservation>& views, const CalibrationResult& full,
                               cv::Size size, const CalibrationOptions& options) {
  CrossValidation cv;
  std::vector<ViewObservation> half[2];
  int k = 0;
  for (size_t i = 0; i < views.size(); ++i) {
    if (!full.views[i].used) continue;
    ViewObservation v = views[i];
    const auto& out = full.views[i].left_out;  // sorted
    for (auto it = out.rbegin(); it != out.rend(); ++it)
      if (size_t(*it) < v.object_mm.size())
        v.object_mm.erase(v.object_mm.begin() + *it), v.image_px.erase(v.image_px.begin() + *it);
    half[k++ % 2].push_back(std::move(v));
  }
  cv.views_a = int(half[0].size()), cv.views_b = int(half[1].size());
  if (cv.views_b < options.min_views) {
    cv.reason = "needs at least " + std::to_string(2 * options.min_views) + " used views, has " + std::to_string(k);
    return cv;
  }
  try {
    // Each half as it is: the outliers (views and points) were already taken out by the full calibration.
    CalibrationOptions o = options;
    o.reject_rms_factor = o.reject_point_factor = 1e9;
    cv.a = calibrate_camera(half[0], size, o).camera;
    cv.b = calibrate_camera(half[1], size, o).camera;
  } catch (const std::exception& e) {
    cv.reason = e.what();
    return cv;
  }
  cv.max_difference_px = max_projection_difference_px(cv.a, cv.b, 8.0, &cv.median_difference_px);
  cv.max_difference_rotated_px = max_projection_difference_px(cv.a, cv.b, 8.0, &cv.median_difference_rotated_px, true);
  cv.done = true;
  return cv;
}

}  // namespace humanpt::calib

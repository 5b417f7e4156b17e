// The two virtual cameras' relative pose (stereo.hpp): a mean of the per-pair poses, then a Ceres bundle over
// the right board poses and the relative pose with the intrinsics fixed; and the mirror alignment check.
#include <humanpt/camera_calibration/stereo.hpp>

#include <ceres/ceres.h>
#include <ceres/rotation.h>
#include <opencv2/calib3d.hpp>

#include <Eigen/Geometry>

#include <cmath>

namespace humanpt::calib {
namespace {

constexpr double kDeg = 180.0 / M_PI;

// One board point seen in the left view: board -> right camera (per-pair pose) -> left camera (relative pose).
struct LeftResidual {
  LeftResidual(const CameraModel& c, const cv::Point3f& X, const cv::Point2f& x) : c_(c), X_{X.x, X.y, X.z}, u_(x.x), v_(x.y) {}
  template <typename T>
  bool operator()(const T* board, const T* rel, T* r) const {
    const T Xb[3] = {T(X_[0]), T(X_[1]), T(X_[2])};
    T pr[3], pl[3];
    ceres::AngleAxisRotatePoint(board, Xb, pr);
    for (int k = 0; k < 3; ++k) pr[k] += board[3 + k];
    ceres::AngleAxisRotatePoint(rel, pr, pl);
    for (int k = 0; k < 3; ++k) pl[k] += rel[3 + k];
    project(pl, r);
    return true;
  }
  template <typename T>
  void project(const T* p, T* r) const {
    const T x = p[0] / p[2], y = p[1] / p[2], r2 = x * x + y * y;
    const auto& k = c_.dist;
    const T radial = T(1) + k[0] * r2 + k[1] * r2 * r2 + k[4] * r2 * r2 * r2;
    const T xd = x * radial + T(2 * k[2]) * x * y + k[3] * (r2 + T(2) * x * x);
    const T yd = y * radial + k[2] * (r2 + T(2) * y * y) + T(2 * k[3]) * x * y;
    r[0] = T(u_) - (c_.fx * xd + c_.cx);
    r[1] = T(v_) - (c_.fy * yd + c_.cy);
  }
  CameraModel c_;
  double X_[3], u_, v_;
};

// The same point in the right view (the per-pair pose only).
struct RightResidual {
  RightResidual(const CameraModel& c, const cv::Point3f& X, const cv::Point2f& x) : l_(c, X, x) {}
  template <typename T>
  bool operator()(const T* board, T* r) const {
    const T Xb[3] = {T(l_.X_[0]), T(l_.X_[1]), T(l_.X_[2])};
    T p[3];
    ceres::AngleAxisRotatePoint(board, Xb, p);
    for (int k = 0; k < 3; ++k) p[k] += board[3 + k];
    l_.project(p, r);
    return true;
  }
  LeftResidual l_;
};

Eigen::Matrix3d to_eigen(const cv::Vec3d& rvec) {
  cv::Matx33d R;
  cv::Rodrigues(rvec, R);
  Eigen::Matrix3d E;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) E(i, j) = R(i, j);
  return E;
}

}  // namespace

StereoResult calibrate_stereo(const std::vector<ViewObservation>& right, const std::vector<ViewObservation>& left,
                              cv::Size size, const CalibrationOptions& options) {
  if (right.size() != left.size())
    throw std::invalid_argument("calibrate_stereo: " + std::to_string(right.size()) + " right views but " +
                                std::to_string(left.size()) + " left views (the n-th of each must show the same board pose)");
  StereoResult s;
  s.right = calibrate_camera(right, size, options);
  s.left = calibrate_camera(left, size, options);
  std::vector<size_t> pairs;
  for (size_t i = 0; i < right.size(); ++i)
    if (s.right.views[i].used && s.left.views[i].used) pairs.push_back(i);
  if (pairs.size() < 3)
    throw TooFewViews(std::to_string(pairs.size()) + " pairs with the board used in both views, at least 3 needed; capture "
                      "the board in the same place with the right, then the left light path covered",
                      int(pairs.size()));
  // Initial relative pose: mean of R_L R_R^T (quaternion mean) and of t_L - R t_R over the pairs.
  Eigen::Vector4d qsum = Eigen::Vector4d::Zero();
  std::vector<Eigen::Matrix3d> Rr, Rl;
  for (size_t i : pairs) {
    Rr.push_back(to_eigen(s.right.views[i].rvec));
    Rl.push_back(to_eigen(s.left.views[i].rvec));
    Eigen::Quaterniond q(Rl.back() * Rr.back().transpose());
    if (q.w() < 0) q.coeffs() *= -1;
    qsum += q.coeffs();
  }
  Eigen::Quaterniond q;
  q.coeffs() = qsum.normalized();
  const Eigen::Matrix3d R0 = q.toRotationMatrix();
  Eigen::Vector3d t0 = Eigen::Vector3d::Zero();
  for (size_t k = 0; k < pairs.size(); ++k) {
    const auto& tr = s.right.views[pairs[k]].tvec_mm;
    const auto& tl = s.left.views[pairs[k]].tvec_mm;
    t0 += Eigen::Vector3d(tl[0], tl[1], tl[2]) - R0 * Eigen::Vector3d(tr[0], tr[1], tr[2]);
  }
  t0 /= double(pairs.size());
  const Eigen::AngleAxisd aa(R0);
  double rel[6] = {aa.angle() * aa.axis().x(), aa.angle() * aa.axis().y(), aa.angle() * aa.axis().z(), t0.x(), t0.y(), t0.z()};

  std::vector<std::array<double, 6>> board(pairs.size());
  ceres::Problem problem;
  int n = 0;
  for (size_t k = 0; k < pairs.size(); ++k) {
    const auto& vr = s.right.views[pairs[k]];
    for (int j = 0; j < 3; ++j) board[k][size_t(j)] = vr.rvec[j], board[k][size_t(3 + j)] = vr.tvec_mm[j];
    const ViewObservation& R = right[pairs[k]];
    const ViewObservation& L = left[pairs[k]];
    for (size_t j = 0; j < R.object_mm.size(); ++j, ++n)
      problem.AddResidualBlock(new ceres::AutoDiffCostFunction<RightResidual, 2, 6>(
                                   new RightResidual(s.right.camera, R.object_mm[j], R.image_px[j])),
                               nullptr, board[k].data());
    for (size_t j = 0; j < L.object_mm.size(); ++j, ++n)
      problem.AddResidualBlock(new ceres::AutoDiffCostFunction<LeftResidual, 2, 6, 6>(
                                   new LeftResidual(s.left.camera, L.object_mm[j], L.image_px[j])),
                               nullptr, board[k].data(), rel);
  }
  ceres::Solver::Options opt;
  opt.linear_solver_type = ceres::DENSE_SCHUR;
  opt.max_num_iterations = 100;
  opt.function_tolerance = opt.parameter_tolerance = opt.gradient_tolerance = 1e-12;
  ceres::Solver::Summary summary;
  ceres::Solve(opt, &problem, &summary);
  const int dof = 2 * n - 6 * int(pairs.size()) - 6;
  const double sigma = dof > 0 ? std::sqrt(2 * summary.final_cost / dof) : 0;
  s.rms_px = std::sqrt(2 * summary.final_cost / std::max(1, n));
  ceres::Covariance::Options copt;
  copt.algorithm_type = ceres::DENSE_SVD;
  ceres::Covariance cov(copt);
  std::vector<std::pair<const double*, const double*>> blocks{{rel, rel}};
  if (cov.Compute(blocks, &problem)) {
    double c[36];
    cov.GetCovarianceBlock(rel, rel, c);
    for (int k = 0; k < 6; ++k) s.sd[size_t(k)] = sigma * std::sqrt(std::max(0.0, c[k * 6 + k])) * (k < 3 ? kDeg : 1.0);
  }
  cv::Rodrigues(cv::Vec3d(rel[0], rel[1], rel[2]), s.R);
  s.T_mm = cv::Vec3d(rel[3], rel[4], rel[5]);
  s.pairs = int(pairs.size());
  return s;
}

MirrorCheck check_mirrors(const CameraModel& right, const CameraModel& left, const cv::Matx33d& R,
                          const cv::Vec3d& T, double z_mm, double tol_px) {
  MirrorCheck m;
  cv::Vec3d rvec;
  cv::Rodrigues(R, rvec);
  m.rx_deg = rvec[0] * kDeg, m.ry_deg = rvec[1] * kDeg, m.rz_deg = rvec[2] * kDeg;
  m.working_distance_mm = z_mm, m.tolerance_px = tol_px;
  // Points at depth z in the right camera, over its image (ideal pinhole: the lens moves both views alike).
  for (int j = 0; j <= 10; ++j)
    for (int i = 0; i <= 10; ++i) {
      const double u = i * (right.width - 1) / 10.0, v = j * (right.height - 1) / 10.0;
      const cv::Vec3d Xr((u - right.cx) / right.fx * z_mm, (v - right.cy) / right.fy * z_mm, z_mm);
      const cv::Vec3d Xl = R * Xr + T;
      if (Xl[2] <= 0) continue;
      const double vl = left.fy * Xl[1] / Xl[2];  // vL - v0L
      m.vertical_disparity_px = std::max(m.vertical_disparity_px, std::abs(vl - (v - right.cy)));
    }
  m.parallel_model_holds = m.vertical_disparity_px <= tol_px;
  return m;
}

}  // namespace humanpt::calib

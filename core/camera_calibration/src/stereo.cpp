// The two virtual cameras' relative pose (stereo.hpp): a mean of the per-pair poses, then a Ceres bundle over
// the right board poses and the relative pose with the intrinsics fixed; and the mirror alignment check.
#include <humanpt/camera_calibration/stereo.hpp>

#include <ceres/ceres.h>
#include <ceres/rotation.h>
#include <opencv2/calib3d.hpp>

#include <Eigen/Geometry>
#include <opencv2/core/eigen.hpp>

#include <algorithm>
#include <cmath>

namespace humanpt::calib {
namespace {

constexpr double kDeg = 180.0 / M_PI;

template <typename T>
void project_with(const T* in, const T* p, T* r, double u, double v) {
  const T x = p[0] / p[2], y = p[1] / p[2], r2 = x * x + y * y;
  const T radial = T(1) + in[4] * r2 + in[5] * r2 * r2 + in[8] * r2 * r2 * r2;
  const T xd = x * radial + T(2) * in[6] * x * y + in[7] * (r2 + T(2) * x * x);
  const T yd = y * radial + in[6] * (r2 + T(2) * y * y) + T(2) * in[7] * x * y;
  r[0] = T(u) - (in[0] * xd + in[2]);
  r[1] = T(v) - (in[1] * yd + in[3]);
}

// A board point in the right view: intrinsics, board pose in the right camera.
struct RightResidual {
  RightResidual(const cv::Point3f& X, const cv::Point2f& x) : X_{X.x, X.y, X.z}, u_(x.x), v_(x.y) {}
  template <typename T>
  bool operator()(const T* in, const T* board, T* r) const {
    const T Xb[3] = {T(X_[0]), T(X_[1]), T(X_[2])};
    T p[3];
    ceres::AngleAxisRotatePoint(board, Xb, p);
    for (int k = 0; k < 3; ++k) p[k] += board[3 + k];
    project_with(in, p, r, u_, v_);
    return true;
  }
  double X_[3], u_, v_;
};

// The same in the left view: board -> right camera -> left camera (the relative pose).
struct LeftResidual {
  LeftResidual(const cv::Point3f& X, const cv::Point2f& x) : X_{X.x, X.y, X.z}, u_(x.x), v_(x.y) {}
  template <typename T>
  bool operator()(const T* in, const T* board, const T* rel, T* r) const {
    const T Xb[3] = {T(X_[0]), T(X_[1]), T(X_[2])};
    T pr[3], pl[3];
    ceres::AngleAxisRotatePoint(board, Xb, pr);
    for (int k = 0; k < 3; ++k) pr[k] += board[3 + k];
    ceres::AngleAxisRotatePoint(rel, pr, pl);
    for (int k = 0; k < 3; ++k) pl[k] += rel[3 + k];
    project_with(in, pl, r, u_, v_);
    return true;
  }
  double X_[3], u_, v_;
};

// The PSVS's lens (psvs_model.cpp): one distortion of the complex image about the real camera's centre,
// normalised by the right view's fx, fy. `kr` = right intrinsics (fx fy cx cy): the normalisation; `k` = this
// view's; `d` = k1 k2 p1 p2 k3.
template <typename T>
void project_psvs(const T* kr, const T* k, const T* d, const T* p, T* r, double u, double v, double u0, double v0) {
  const T iu = k[0] * p[0] / p[2] + k[2], iv = k[1] * p[1] / p[2] + k[3];  // ideal pixel of this view
  const T x = (iu - T(u0)) / kr[0], y = (iv - T(v0)) / kr[1], r2 = x * x + y * y;
  const T radial = T(1) + d[0] * r2 + d[1] * r2 * r2 + d[4] * r2 * r2 * r2;
  const T xd = x * radial + T(2) * d[2] * x * y + d[3] * (r2 + T(2) * x * x);
  const T yd = y * radial + d[2] * (r2 + T(2) * y * y) + T(2) * d[3] * x * y;
  r[0] = T(u) - (T(u0) + kr[0] * xd);
  r[1] = T(v) - (T(v0) + kr[1] * yd);
}

struct PsvsRightResidual {
  PsvsRightResidual(const cv::Point3f& X, const cv::Point2f& x, double u0, double v0)
      : X_{X.x, X.y, X.z}, u_(x.x), v_(x.y), u0_(u0), v0_(v0) {}
  template <typename T>
  bool operator()(const T* kr, const T* d, const T* board, T* r) const {
    const T Xb[3] = {T(X_[0]), T(X_[1]), T(X_[2])};
    T p[3];
    ceres::AngleAxisRotatePoint(board, Xb, p);
    for (int k = 0; k < 3; ++k) p[k] += board[3 + k];
    project_psvs(kr, kr, d, p, r, u_, v_, u0_, v0_);
    return true;
  }
  double X_[3], u_, v_, u0_, v0_;
};

struct PsvsLeftResidual {
  PsvsLeftResidual(const cv::Point3f& X, const cv::Point2f& x, double u0, double v0)
      : X_{X.x, X.y, X.z}, u_(x.x), v_(x.y), u0_(u0), v0_(v0) {}
  template <typename T>
  bool operator()(const T* kr, const T* kl, const T* d, const T* board, const T* rel, T* r) const {
    const T Xb[3] = {T(X_[0]), T(X_[1]), T(X_[2])};
    T pr[3], pl[3];
    ceres::AngleAxisRotatePoint(board, Xb, pr);
    for (int k = 0; k < 3; ++k) pr[k] += board[3 + k];
    ceres::AngleAxisRotatePoint(rel, pr, pl);
    for (int k = 0; k < 3; ++k) pl[k] += rel[3 + k];
    project_psvs(kr, kl, d, pl, r, u_, v_, u0_, v0_);
    return true;
  }
  double X_[3], u_, v_, u0_, v0_;
};

std::array<double, 9> params_of(const CameraModel& c) {
  return {c.fx, c.fy, c.cx, c.cy, c.dist[0], c.dist[1], c.dist[2], c.dist[3], c.dist[4]};
}
void set_params(CameraModel& c, const std::array<double, 9>& p) {
  c.fx = p[0], c.fy = p[1], c.cx = p[2], c.cy = p[3];
  for (int k = 0; k < 5; ++k) c.dist[size_t(k)] = p[size_t(4 + k)];
}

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
  // A board's detection order is only defined up to its half turn (x, y) -> (W - x, H - y), and the two
  // views of a pair may disagree. The relative rotation of the true correspondence is the smaller one (the
  // two virtual cameras are nearly parallel; a stereo rig's are within tens of degrees), so where the half
  // turn gives the smaller rotation the left view's points are matched to the turned board points.
  std::vector<std::vector<cv::Point3f>> left_obj(pairs.size());
  Eigen::Vector4d qsum = Eigen::Vector4d::Zero();
  std::vector<Eigen::Vector3d> t_left(pairs.size());
  std::vector<Eigen::Matrix3d> Rr, Rl;
  for (size_t k = 0; k < pairs.size(); ++k) {
    const size_t i = pairs[k];
    const auto& obj = left[i].object_mm;
    float x0 = 1e30f, x1 = -1e30f, y0 = 1e30f, y1 = -1e30f;
    for (const auto& X : obj) x0 = std::min(x0, X.x), x1 = std::max(x1, X.x), y0 = std::min(y0, X.y), y1 = std::max(y1, X.y);
    const Eigen::Matrix3d Rz = Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    const Eigen::Vector3d c(x0 + x1, y0 + y1, 0);
    Rr.push_back(to_eigen(s.right.views[i].rvec));
    const Eigen::Matrix3d RL = to_eigen(s.left.views[i].rvec);
    const Eigen::Vector3d tL(s.left.views[i].tvec_mm[0], s.left.views[i].tvec_mm[1], s.left.views[i].tvec_mm[2]);
    // Left points k seen as board points turn(X_k): its pose of the right board frame is pose o turn^-1.
    // turn(X) = Rz X + c, so X = Rz (X' - c): R' = RL Rz, t' = tL - RL Rz c.
    const Eigen::Matrix3d RLt = RL * Rz;
    const Eigen::Vector3d tLt = tL - RL * Rz * c;
    const double a_as_is = Eigen::AngleAxisd(RL * Rr.back().transpose()).angle();
    const double a_turned = Eigen::AngleAxisd(RLt * Rr.back().transpose()).angle();
    const bool turned = a_turned < a_as_is;
    Rl.push_back(turned ? RLt : RL);
    t_left[k] = turned ? tLt : tL;
    left_obj[k] = obj;
    if (turned)
      for (auto& X : left_obj[k]) X = cv::Point3f(x0 + x1 - X.x, y0 + y1 - X.y, X.z);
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
    t0 += t_left[k] - R0 * Eigen::Vector3d(tr[0], tr[1], tr[2]);
  }
  t0 /= double(pairs.size());
  const Eigen::AngleAxisd aa(R0);
  double rel[6] = {aa.angle() * aa.axis().x(), aa.angle() * aa.axis().y(), aa.angle() * aa.axis().z(), t0.x(), t0.y(), t0.z()};

  // Joint refinement (as stereoCalibrate without fixed intrinsics): both cameras' intrinsics, the board
  // poses and the relative pose; the intrinsics start from the separate calibrations.
  std::array<double, 9> in_r = params_of(s.right.camera), in_l = params_of(s.left.camera);
  std::vector<std::array<double, 6>> board(pairs.size());
  ceres::Problem problem;
  int n = 0;
  for (size_t k = 0; k < pairs.size(); ++k) {
    const auto& vr = s.right.views[pairs[k]];
    for (int j = 0; j < 3; ++j) board[k][size_t(j)] = vr.rvec[j], board[k][size_t(3 + j)] = vr.tvec_mm[j];
    const ViewObservation& R = right[pairs[k]];
    const ViewObservation& L = left[pairs[k]];
    for (size_t j = 0; j < R.object_mm.size(); ++j, ++n)
      problem.AddResidualBlock(new ceres::AutoDiffCostFunction<RightResidual, 2, 9, 6>(
                                   new RightResidual(R.object_mm[j], R.image_px[j])),
                               nullptr, in_r.data(), board[k].data());
    for (size_t j = 0; j < L.object_mm.size(); ++j, ++n)
      problem.AddResidualBlock(new ceres::AutoDiffCostFunction<LeftResidual, 2, 9, 6, 6>(
                                   new LeftResidual(left_obj[k][j], L.image_px[j])),
                               nullptr, in_l.data(), board[k].data(), rel);
  }
  ceres::Solver::Options opt;
  opt.linear_solver_type = ceres::DENSE_SCHUR;
  opt.max_num_iterations = 100;
  opt.function_tolerance = opt.parameter_tolerance = opt.gradient_tolerance = 1e-12;
  ceres::Solver::Summary summary;
  ceres::Solve(opt, &problem, &summary);
  const int dof = 2 * n - 6 * int(pairs.size()) - 6 - 18;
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
  set_params(s.right.camera, in_r);
  set_params(s.left.camera, in_l);
  s.pairs = int(pairs.size());

  // The PSVS's one-lens model, from the per-view solution: the real camera has one lens, which each
  // virtual view sees off its own centre; two independent lens estimates cannot be one PsvsModel.
  PsvsLensFit& f = s.psvs;
  f.u0 = 0.5 * (in_r[2] + in_l[2]), f.v0 = 0.5 * (in_r[3] + in_l[3]);
  double kr[4] = {in_r[0], in_r[1], in_r[2], in_r[3]}, kl[4] = {in_l[0], in_l[1], in_l[2], in_l[3]};
  double d[5] = {in_r[4], in_r[5], in_r[6], in_r[7], in_r[8]};
  double rel2[6];
  std::copy(rel, rel + 6, rel2);
  std::vector<std::array<double, 6>> board2 = board;
  ceres::Problem p2;
  for (size_t k = 0; k < pairs.size(); ++k) {
    const ViewObservation& R = right[pairs[k]];
    const ViewObservation& L = left[pairs[k]];
    for (size_t j = 0; j < R.object_mm.size(); ++j)
      p2.AddResidualBlock(new ceres::AutoDiffCostFunction<PsvsRightResidual, 2, 4, 5, 6>(
                              new PsvsRightResidual(R.object_mm[j], R.image_px[j], f.u0, f.v0)),
                          nullptr, kr, d, board2[k].data());
    for (size_t j = 0; j < L.object_mm.size(); ++j)
      p2.AddResidualBlock(new ceres::AutoDiffCostFunction<PsvsLeftResidual, 2, 4, 4, 5, 6, 6>(
                              new PsvsLeftResidual(left_obj[k][j], L.image_px[j], f.u0, f.v0)),
                          nullptr, kr, kl, d, board2[k].data(), rel2);
  }
  ceres::Solver::Summary s2;
  ceres::Solve(opt, &p2, &s2);
  if (s2.IsSolutionUsable()) {
    f.fitted = true;
    f.right = s.right.camera, f.left = s.left.camera;
    f.right.fx = kr[0], f.right.fy = kr[1], f.right.cx = kr[2], f.right.cy = kr[3];
    f.left.fx = kl[0], f.left.fy = kl[1], f.left.cx = kl[2], f.left.cy = kl[3];
    for (int k = 0; k < 5; ++k) f.dist[size_t(k)] = d[k];
    cv::Rodrigues(cv::Vec3d(rel2[0], rel2[1], rel2[2]), f.R);
    f.T_mm = cv::Vec3d(rel2[3], rel2[4], rel2[5]);
    f.rms_px = std::sqrt(2 * s2.final_cost / std::max(1, n));
    // The covariance of what psvs.yaml holds (stereo.hpp's order), scaled by this fit's residual variance.
    // Sparse QR: with many pairs the board poses make the Jacobian too large for a dense SVD.
    const int dof2 = 2 * n - 6 * int(pairs.size()) - PsvsLensFit::kParams;
    const double var2 = dof2 > 0 ? 2 * s2.final_cost / dof2 : 0;
    ceres::Covariance::Options copt2;
    copt2.algorithm_type = ceres::SPARSE_QR;
    ceres::Covariance cov2(copt2);
    const std::vector<const double*> used{kr, kl, d, rel2};
    std::vector<double> c(size_t(PsvsLensFit::kParams * PsvsLensFit::kParams));
    if (var2 > 0 && cov2.Compute(used, &p2) && cov2.GetCovarianceMatrix(used, c.data())) {
      for (double& x : c) x *= var2;
      f.covariance = std::move(c);
    }
  }
  return s;
}

cv::Vec3d rotation_vector(const cv::Matx33d& R) {
  Eigen::Matrix3d E;
  cv::cv2eigen(R, E);
  const Eigen::AngleAxisd aa(E);  // through the quaternion: no small-angle cut-off
  const Eigen::Vector3d v = aa.angle() * aa.axis();
  return {v.x(), v.y(), v.z()};
}

MirrorCheck check_mirrors(const CameraModel& right, const CameraModel& left, const cv::Matx33d& R,
                          const cv::Vec3d& T, double z_mm, double tol_px) {
  MirrorCheck m;
  const cv::Vec3d rvec = rotation_vector(R);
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

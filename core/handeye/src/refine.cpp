// Joint refinement (refine.hpp). Rotations are perturbations on the left of the start (R = exp(w) R0), so
// that w is small, has no singularity, and its covariance is directly the rotation's uncertainty about the
// axes of the frame the pose maps into (F for fTc).
#include "refine.hpp"

#include <ceres/ceres.h>
#include <ceres/rotation.h>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>

#include <cmath>

namespace humanpt::handeye::detail {
namespace {

// The common chain: target point P (O) -> camera frame, given the parameter blocks.
struct Chain {
  Mat3 R_fb;    // bTf^-1 rotation (station constant)
  Vec3 t_fb;
  Mat3 Rf0_T;   // start rotation of fTc, transposed
  Mat3 Ro0;     // start rotation of bTo
  Vec3 P;
  Vec3 view = Vec3::Zero();  // the camera model's optical centre in C (a PSVS view), 0 for a plain camera

  template <typename T>
  void to_camera(const T* wf, const T* tf, const T* wo, const T* to, const T* s, T* pc) const {
    T q[3], qb[3];
    for (int r = 0; r < 3; ++r) q[r] = s[0] * (Ro0(r, 0) * P.x() + Ro0(r, 1) * P.y() + Ro0(r, 2) * P.z());
    ceres::AngleAxisRotatePoint(wo, q, qb);
    T pb[3] = {qb[0] + to[0], qb[1] + to[1], qb[2] + to[2]};
    T d[3];
    for (int r = 0; r < 3; ++r) d[r] = R_fb(r, 0) * pb[0] + R_fb(r, 1) * pb[1] + R_fb(r, 2) * pb[2] + t_fb(r) - tf[r];
    finish(wf, d, pc);
  }

  // The same with the arm's pose corrected: bTf' = bTf [exp(dw) | dt], so p_f' = exp(-dw) (p_f - dt).
  template <typename T>
  void to_camera(const T* wf, const T* tf, const T* wo, const T* to, const T* s, const T* delta, T* pc) const {
    T q[3], qb[3];
    for (int r = 0; r < 3; ++r) q[r] = s[0] * (Ro0(r, 0) * P.x() + Ro0(r, 1) * P.y() + Ro0(r, 2) * P.z());
    ceres::AngleAxisRotatePoint(wo, q, qb);
    T pb[3] = {qb[0] + to[0], qb[1] + to[1], qb[2] + to[2]};
    T pf[3];
    for (int r = 0; r < 3; ++r) pf[r] = R_fb(r, 0) * pb[0] + R_fb(r, 1) * pb[1] + R_fb(r, 2) * pb[2] + t_fb(r) - delta[r];
    const T minus_dw[3] = {-delta[3], -delta[4], -delta[5]};
    T pf2[3];
    ceres::AngleAxisRotatePoint(minus_dw, pf, pf2);
    T d[3] = {pf2[0] - tf[0], pf2[1] - tf[1], pf2[2] - tf[2]};
    finish(wf, d, pc);
  }

  template <typename T>
  void finish(const T* wf, const T* d, T* pc) const {
    const T minus_wf[3] = {-wf[0], -wf[1], -wf[2]};
    T e[3];
    ceres::AngleAxisRotatePoint(minus_wf, d, e);
    for (int r = 0; r < 3; ++r) pc[r] = Rf0_T(r, 0) * e[0] + Rf0_T(r, 1) * e[1] + Rf0_T(r, 2) * e[2] - view(r);
  }
};

template <typename T>
bool project(const calib::CameraModel& c, const Vec2& uv, double inv_sigma, const T* pc, T* r);

struct PixelCost {
  Chain chain;
  Vec2 uv;
  calib::CameraModel c;
  template <typename T>
  bool operator()(const T* wf, const T* tf, const T* wo, const T* to, const T* s, T* r) const {
    T pc[3];
    chain.to_camera(wf, tf, wo, to, s, pc);
    return project(c, uv, 1.0, pc, r);
  }
};

struct PixelCostRobot {
  Chain chain;
  Vec2 uv;
  calib::CameraModel c;
  double inv_sigma;
  template <typename T>
  bool operator()(const T* wf, const T* tf, const T* wo, const T* to, const T* s, const T* delta, T* r) const {
    T pc[3];
    chain.to_camera(wf, tf, wo, to, s, delta, pc);
    return project(c, uv, inv_sigma, pc, r);
  }
};

// A 3D point's residual: W (predicted - measured) / sigma_3d (W the point's shape, Station::camera_sqrt_info).
template <typename T>
void shaped_point_residual(const Mat3& w_over_sigma, const Vec3& measured, const T* pc, T* r) {
  const T d[3] = {pc[0] - measured(0), pc[1] - measured(1), pc[2] - measured(2)};
  for (int i = 0; i < 3; ++i) r[i] = w_over_sigma(i, 0) * d[0] + w_over_sigma(i, 1) * d[1] + w_over_sigma(i, 2) * d[2];
}

struct PointCostRobot {
  Chain chain;
  Vec3 measured;
  Mat3 w_over_sigma;
  template <typename T>
  bool operator()(const T* wf, const T* tf, const T* wo, const T* to, const T* s, const T* delta, T* r) const {
    T pc[3];
    chain.to_camera(wf, tf, wo, to, s, delta, pc);
    shaped_point_residual(w_over_sigma, measured, pc, r);
    return true;
  }
};

// The prior on one station's arm pose error.
struct RobotPrior {
  double inv_sd_mm, inv_sd_rad;
  template <typename T>
  bool operator()(const T* delta, T* r) const {
    for (int i = 0; i < 3; ++i) r[i] = delta[i] * inv_sd_mm, r[3 + i] = delta[3 + i] * inv_sd_rad;
    return true;
  }
};

template <typename T>
bool project(const calib::CameraModel& c, const Vec2& uv, double inv_sigma, const T* pc, T* r) {
  {
    if (pc[2] <= T(1e-6)) return false;
    const T x = pc[0] / pc[2], y = pc[1] / pc[2];
    const T r2 = x * x + y * y;
    const auto& k = c.dist;  // OpenCV's order k1 k2 p1 p2 k3
    const T radial = 1.0 + k[0] * r2 + k[1] * r2 * r2 + k[4] * r2 * r2 * r2;
    const T xd = x * radial + 2.0 * k[2] * x * y + k[3] * (r2 + 2.0 * x * x);
    const T yd = y * radial + k[2] * (r2 + 2.0 * y * y) + 2.0 * k[3] * x * y;
    r[0] = (c.fx * xd + c.cx - uv.x()) * inv_sigma;
    r[1] = (c.fy * yd + c.cy - uv.y()) * inv_sigma;
    return true;
  }
}

// The same projection with the intrinsics as parameters (k: fx fy cx cy k1 k2 p1 p2 k3), for their refinement
// and for the sensitivity of the solution to them.
template <typename T>
bool project_k(const T* k, const Vec2& uv, double inv_sigma, const T* pc, T* r) {
  if (pc[2] <= T(1e-6)) return false;
  const T x = pc[0] / pc[2], y = pc[1] / pc[2];
  const T r2 = x * x + y * y;
  const T radial = 1.0 + k[4] * r2 + k[5] * r2 * r2 + k[8] * r2 * r2 * r2;
  const T xd = x * radial + 2.0 * k[6] * x * y + k[7] * (r2 + 2.0 * x * x);
  const T yd = y * radial + k[6] * (r2 + 2.0 * y * y) + 2.0 * k[7] * x * y;
  r[0] = (k[0] * xd + k[2] - uv.x()) * inv_sigma;
  r[1] = (k[1] * yd + k[3] - uv.y()) * inv_sigma;
  return true;
}

struct PixelCostK {
  Chain chain;
  Vec2 uv;
  double inv_sigma;
  template <typename T>
  bool operator()(const T* wf, const T* tf, const T* wo, const T* to, const T* s, const T* k, T* r) const {
    T pc[3];
    chain.to_camera(wf, tf, wo, to, s, pc);
    return project_k(k, uv, inv_sigma, pc, r);
  }
};

struct PixelCostRobotK {
  Chain chain;
  Vec2 uv;
  double inv_sigma;
  template <typename T>
  bool operator()(const T* wf, const T* tf, const T* wo, const T* to, const T* s, const T* delta, const T* k, T* r) const {
    T pc[3];
    chain.to_camera(wf, tf, wo, to, s, delta, pc);
    return project_k(k, uv, inv_sigma, pc, r);
  }
};

// The Gaussian prior on the intrinsics: r = W (k - k0), W the prior's square root information.
class IntrinsicsPriorCost : public ceres::CostFunction {
 public:
  IntrinsicsPriorCost(const Eigen::MatrixXd& W, const Eigen::Matrix<double, 9, 1>& k0) : W_(W), k0_(k0) {
    set_num_residuals(static_cast<int>(W.rows()));
    mutable_parameter_block_sizes()->push_back(9);
  }
  bool Evaluate(double const* const* x, double* r, double** J) const override {
    const Eigen::Map<const Eigen::Matrix<double, 9, 1>> k(x[0]);
    Eigen::Map<Eigen::VectorXd>(r, W_.rows()) = W_ * (k - k0_);
    if (J && J[0]) Eigen::Map<Eigen::Matrix<double, Eigen::Dynamic, 9, Eigen::RowMajor>>(J[0], W_.rows(), 9) = W_;
    return true;
  }

 private:
  Eigen::MatrixXd W_;
  Eigen::Matrix<double, 9, 1> k0_;
};

Eigen::Matrix<double, 9, 1> intrinsics_vector(const calib::CameraModel& c) {
  Eigen::Matrix<double, 9, 1> k;
  k << c.fx, c.fy, c.cx, c.cy, c.dist[0], c.dist[1], c.dist[2], c.dist[3], c.dist[4];
  return k;
}

calib::CameraModel with_intrinsics(calib::CameraModel c, const double* k) {
  c.fx = k[0], c.fy = k[1], c.cx = k[2], c.cy = k[3];
  for (int i = 0; i < 5; ++i) c.dist[std::size_t(i)] = k[4 + i];
  return c;
}

// Dense Jacobian of the chosen residual blocks with respect to the chosen parameter blocks (the loss applied,
// as the last iteration weighted it), with the residuals; false when Ceres cannot evaluate it.
bool dense_jacobian(ceres::Problem& problem, const std::vector<ceres::ResidualBlockId>& blocks, const std::vector<double*>& parameters,
                    Eigen::MatrixXd& J, std::vector<double>& res) {
  ceres::Problem::EvaluateOptions eo;
  eo.residual_blocks = blocks;
  eo.parameter_blocks = parameters;
  ceres::CRSMatrix crs;
  if (!problem.Evaluate(eo, nullptr, &res, nullptr, &crs)) return false;
  J = Eigen::MatrixXd::Zero(crs.num_rows, crs.num_cols);
  for (int r = 0; r < crs.num_rows; ++r)
    for (int i = crs.rows[r]; i < crs.rows[r + 1]; ++i) J(r, crs.cols[i]) = crs.values[i];
  return true;
}

struct PointCost {
  Chain chain;
  Vec3 measured;
  Mat3 w_over_sigma;
  template <typename T>
  bool operator()(const T* wf, const T* tf, const T* wo, const T* to, const T* s, T* r) const {
    T pc[3];
    chain.to_camera(wf, tf, wo, to, s, pc);
    shaped_point_residual(w_over_sigma, measured, pc, r);
    return true;
  }
};

Mat3 shape_of(const Station& s, std::size_t i) { return s.camera_sqrt_info.empty() ? Mat3::Identity() : s.camera_sqrt_info[i]; }

Vec3 camera_point(const Station& s, std::size_t i, const Pose& fTc, const Pose& bTo, double scale) {
  const Vec3 pb = bTo * (scale * s.target_mm[i]);
  return (s.bTf * fTc).inverse() * pb;
}

}  // namespace

std::vector<Vec2> residuals_px(const Station& s, const calib::CameraModel& c, const Pose& fTc, const Pose& bTo, double scale,
                               const Vec3& view_mm) {
  std::vector<Vec2> out;
  for (std::size_t i = 0; i < s.target_mm.size(); ++i) {
    const Vec3 pc = camera_point(s, i, fTc, bTo, scale) - view_mm;
    const cv::Point2d px = c.project_normalised(pc.x() / pc.z(), pc.y() / pc.z());
    out.emplace_back(px.x - s.image_px[i].x(), px.y - s.image_px[i].y());
  }
  return out;
}

std::vector<Vec3> residuals_3d(const Station& s, const Pose& fTc, const Pose& bTo, double scale) {
  std::vector<Vec3> out;
  for (std::size_t i = 0; i < s.target_mm.size(); ++i) out.push_back(camera_point(s, i, fTc, bTo, scale) - s.camera_mm[i]);
  return out;
}

std::vector<Vec3> shaped_residuals_3d(const Station& s, const Pose& fTc, const Pose& bTo, double scale) {
  std::vector<Vec3> out = residuals_3d(s, fTc, bTo, scale);
  for (std::size_t i = 0; i < out.size(); ++i) out[i] = shape_of(s, i) * out[i];
  return out;
}

namespace {

// Square root information of a covariance S (W'W = S^+), in correlation form so that px^2 and the distortion's
// tiny variances are decomposed alike; a direction of zero variance gets no row (no information).
Eigen::MatrixXd sqrt_information(const Eigen::MatrixXd& S) {
  const int n = static_cast<int>(S.rows());
  Eigen::VectorXd d_inv = Eigen::VectorXd::Zero(n);
  for (int i = 0; i < n; ++i) d_inv(i) = S(i, i) > 0 ? 1.0 / std::sqrt(S(i, i)) : 0.0;
  const Eigen::MatrixXd C = d_inv.asDiagonal() * S * d_inv.asDiagonal();
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(C);
  std::vector<int> keep;
  for (int i = 0; i < n; ++i)
    if (es.eigenvalues()(i) > 1e-12 * std::max(1.0, es.eigenvalues().maxCoeff())) keep.push_back(i);
  Eigen::MatrixXd W(static_cast<int>(keep.size()), n);
  for (std::size_t r = 0; r < keep.size(); ++r)
    W.row(int(r)) = (es.eigenvectors().col(keep[r]).transpose() * d_inv.asDiagonal()) / std::sqrt(es.eigenvalues()(keep[r]));
  return W;
}

}  // namespace

Eigen::MatrixXd prior_square_root(const IntrinsicsCovariance& c, IntrinsicsMode mode) {
  if (mode == IntrinsicsMode::all) return sqrt_information(c.cov);
  // Pinhole: the lens is held at its value d0, so the prior on k4 = (fx fy cx cy) is the one conditional on
  // the lens, k4 | d ~ N(k4_0 + G (d - d0), S44 - G S4d'), G = S4d Sdd^-1, written over all nine parameters
  // (W = [W4, -W4 G]): at d = d0 the conditional prior, and the Jacobian in d that propagates the lens's own
  // uncertainty (refine's d fTc / d d) including the prior's dependence on it.
  const Eigen::MatrixXd S44 = c.cov.topLeftCorner(4, 4), S4d = c.cov.topRightCorner(4, 5), Sdd = c.cov.bottomRightCorner(5, 5);
  const Eigen::MatrixXd Wd = sqrt_information(Sdd);
  const Eigen::MatrixXd G = S4d * (Wd.transpose() * Wd);  // S4d Sdd^+
  const Eigen::MatrixXd W4 = sqrt_information(S44 - G * S4d.transpose());
  Eigen::MatrixXd W(W4.rows(), 9);
  W.leftCols(4) = W4, W.rightCols(5) = -W4 * G;
  return W;
}

RefineResult refine(const RefineProblem& p) {
  RefineResult out;
  double wf[3] = {0, 0, 0}, tf[3], wo[3] = {0, 0, 0}, to[3], s[1] = {p.scale};
  // The intrinsics as a parameter block: refined (joint), or held constant to propagate their covariance.
  const bool joint = p.pixels && p.intrinsics != IntrinsicsMode::fixed;
  const bool has_prior = p.intrinsics_cov && p.intrinsics_cov->known();
  const bool propagate = p.pixels && !joint && p.covariance && has_prior;
  const bool with_k = joint || propagate;
  Eigen::Matrix<double, 9, 1> kin = Eigen::Matrix<double, 9, 1>::Zero();
  if (p.pixels) kin = intrinsics_vector(*p.camera);
  for (int i = 0; i < 3; ++i) tf[i] = p.fTc.translation()(i), to[i] = p.bTo.translation()(i);
  const Mat3 Rf0 = p.fTc.linear(), Ro0 = p.bTo.linear();

  ceres::Problem problem;
  ceres::LossFunction* loss = new ceres::HuberLoss(p.huber);  // shared by every residual; the problem owns it once
  int m = 0;
  const bool robot = p.robot_sd_mm > 0 && p.robot_sd_deg > 0;
  std::vector<std::array<double, 6>> delta(p.use.size(), std::array<double, 6>{0, 0, 0, 0, 0, 0});
  std::vector<ceres::ResidualBlockId> observation_blocks, prior_blocks;  // for the variance components
  for (std::size_t k = 0; k < p.use.size(); ++k) {
    const int idx = p.use[k];
    const Station& st = (*p.stations)[idx];
    const Pose fTb = st.bTf.inverse();
    if (robot)
      prior_blocks.push_back(problem.AddResidualBlock(
          new ceres::AutoDiffCostFunction<RobotPrior, 6, 6>(new RobotPrior{1.0 / p.robot_sd_mm, 1.0 / deg2rad(p.robot_sd_deg)}), nullptr,
          delta[k].data()));
    for (std::size_t i = 0; i < st.target_mm.size(); ++i) {
      Chain ch{fTb.linear(), fTb.translation(), Rf0.transpose(), Ro0, st.target_mm[i], p.pixels ? p.view_mm : Vec3::Zero()};
      ceres::CostFunction* cost;
      if (with_k) {
        const double inv_sigma = robot || joint ? 1.0 / p.pixel_sigma : 1.0;
        if (robot) {
          cost = new ceres::AutoDiffCostFunction<PixelCostRobotK, 2, 3, 3, 3, 3, 1, 6, 9>(new PixelCostRobotK{ch, st.image_px[i], inv_sigma});
          observation_blocks.push_back(problem.AddResidualBlock(cost, loss, wf, tf, wo, to, s, delta[k].data(), kin.data()));
        } else {
          cost = new ceres::AutoDiffCostFunction<PixelCostK, 2, 3, 3, 3, 3, 1, 9>(new PixelCostK{ch, st.image_px[i], inv_sigma});
          observation_blocks.push_back(problem.AddResidualBlock(cost, loss, wf, tf, wo, to, s, kin.data()));
        }
        m += 2;
        continue;
      }
      if (robot) {
        if (p.pixels) {
          cost = new ceres::AutoDiffCostFunction<PixelCostRobot, 2, 3, 3, 3, 3, 1, 6>(
              new PixelCostRobot{ch, st.image_px[i], *p.camera, 1.0 / p.pixel_sigma});
          m += 2;
        } else {
          cost = new ceres::AutoDiffCostFunction<PointCostRobot, 3, 3, 3, 3, 3, 1, 6>(new PointCostRobot{ch, st.camera_mm[i], shape_of(st, i) / p.sigma_3d_mm});
          m += 3;
        }
        observation_blocks.push_back(problem.AddResidualBlock(cost, loss, wf, tf, wo, to, s, delta[k].data()));
        continue;
      }
      if (p.pixels) {
        cost = new ceres::AutoDiffCostFunction<PixelCost, 2, 3, 3, 3, 3, 1>(new PixelCost{ch, st.image_px[i], *p.camera});
        m += 2;
      } else {
        cost = new ceres::AutoDiffCostFunction<PointCost, 3, 3, 3, 3, 3, 1>(new PointCost{ch, st.camera_mm[i], shape_of(st, i) / p.sigma_3d_mm});
        m += 3;
      }
      observation_blocks.push_back(problem.AddResidualBlock(cost, loss, wf, tf, wo, to, s));
    }
  }
  if (!p.free_scale) problem.SetParameterBlockConstant(s);
  int k_free = 0, k_prior_rows = 0;
  std::vector<ceres::ResidualBlockId> k_prior_blocks;
  if (joint) {
    k_free = p.intrinsics == IntrinsicsMode::all ? 9 : 4;
    if (p.intrinsics == IntrinsicsMode::pinhole) problem.SetManifold(kin.data(), new ceres::SubsetManifold(9, {4, 5, 6, 7, 8}));
    if (has_prior) {
      const Eigen::MatrixXd W = prior_square_root(*p.intrinsics_cov, p.intrinsics);
      k_prior_rows = static_cast<int>(W.rows());
      if (k_prior_rows > 0)
        k_prior_blocks.push_back(problem.AddResidualBlock(new IntrinsicsPriorCost(W, intrinsics_vector(p.prior_camera)), nullptr, kin.data()));
    }
  } else if (with_k) {
    problem.SetParameterBlockConstant(kin.data());
  }
  ceres::Solver::Options so;
  so.linear_solver_type = ceres::DENSE_QR;
  so.max_num_iterations = 200;
  so.function_tolerance = 1e-14;
  so.parameter_tolerance = 1e-14;
  so.gradient_tolerance = 1e-14;
  so.num_threads = 1;
  ceres::Solver::Summary summary;
  ceres::Solve(so, &problem, &summary);
  if (!summary.IsSolutionUsable()) {
    out.message = "Ceres: " + summary.message;
    return out;
  }
  auto rot = [](const double* w, const Mat3& R0) {
    const Vec3 v(w[0], w[1], w[2]);
    return Mat3(rotation_from_vector(v) * R0);
  };
  out.fTc = Pose::Identity(), out.bTo = Pose::Identity();
  out.fTc.linear() = rot(wf, Rf0), out.fTc.translation() = Vec3(tf[0], tf[1], tf[2]);
  out.bTo.linear() = rot(wo, Ro0), out.bTo.translation() = Vec3(to[0], to[1], to[2]);
  out.scale = s[0];
  out.points = m / (p.pixels ? 2 : 3);
  if (p.pixels) out.camera = with_intrinsics(*p.camera, kin.data());

  // Plain (not robustified) residuals for the RMS (as measured) and the dof-corrected sigma (3D: weighted by
  // each point's shape, in units of sigma_3d).
  double ss = 0, ss_measured = 0;
  for (int idx : p.use) {
    const Station& st = (*p.stations)[idx];
    if (p.pixels) {
      for (const Vec2& r : residuals_px(st, out.camera, out.fTc, out.bTo, out.scale, p.view_mm)) ss += r.squaredNorm();
    } else {
      for (const Vec3& r : shaped_residuals_3d(st, out.fTc, out.bTo, out.scale)) ss += r.squaredNorm() / (p.sigma_3d_mm * p.sigma_3d_mm);
      for (const Vec3& r : residuals_3d(st, out.fTc, out.bTo, out.scale)) ss_measured += r.squaredNorm();
    }
  }
  out.corrections = delta;
  // The free parameters in a fixed order (fTc's rotation and translation first), for the dense Jacobians.
  std::vector<double*> theta{wf, tf, wo, to};
  if (p.free_scale) theta.push_back(s);
  if (robot)
    for (auto& d : delta) theta.push_back(d.data());
  std::vector<ceres::ResidualBlockId> fit_blocks = observation_blocks;
  fit_blocks.insert(fit_blocks.end(), prior_blocks.begin(), prior_blocks.end());
  if (robot && p.variance_components) {
    // The whitened Jacobian J of every free parameter at the solution (the loss applied, as the last
    // iteration weighted it); h_ii = J_i (J'J)^-1 J_i' is residual i's share of the parameters, 1 - h_ii its
    // redundancy. Dense: 12 + 6 n parameters (and the intrinsics when refined, whose prior rows come last and
    // belong to no group).
    std::vector<double*> params = theta;
    std::vector<ceres::ResidualBlockId> blocks = fit_blocks;
    if (joint) params.push_back(kin.data()), blocks.insert(blocks.end(), k_prior_blocks.begin(), k_prior_blocks.end());
    std::vector<double> res;
    Eigen::MatrixXd J;
    if (dense_jacobian(problem, blocks, params, J, res)) {
      const Eigen::LDLT<Eigen::MatrixXd> N(J.transpose() * J);
      const Eigen::MatrixXd X = N.solve(J.transpose());
      const int n_robot = 6 * static_cast<int>(prior_blocks.size());
      const int n_obs = static_cast<int>(J.rows()) - n_robot - k_prior_rows;
      VarianceGroups& g = out.components;
      for (int r = 0; r < n_obs + n_robot; ++r) {
        const int group = r < n_obs ? 0 : ((r - n_obs) % 6 < 3 ? 1 : 2);
        g.vtpv[group] += res[r] * res[r];
        g.redundancy[group] += 1.0 - J.row(r).dot(X.col(r));
        ++g.count[group];
      }
      g.done = N.info() == Eigen::Success && std::isfinite(g.redundancy[0] + g.redundancy[1] + g.redundancy[2]);
    }
  }
  // Parameters less the rows that pin them: the intrinsics' prior rows pin as many of their parameters.
  const int n_par = 12 + (p.free_scale ? 1 : 0) + k_free - k_prior_rows;
  out.rms = std::sqrt((p.pixels ? ss : ss_measured) / std::max(1, m / (p.pixels ? 2 : 3)));  // px, or mm
  out.sigma = std::sqrt(ss / std::max(1, m - n_par));
  if (!p.pixels) out.sigma *= p.sigma_3d_mm;

  if (p.covariance) {
    ceres::Covariance::Options co;
    co.algorithm_type = ceres::DENSE_SVD;
    co.null_space_rank = -1;  // a rank-deficient problem gives large, not failed, variances
    ceres::Covariance cov(co);
    std::vector<std::pair<const double*, const double*>> blocks{{tf, tf}, {wf, wf}, {tf, wf}};
    if (p.free_scale) blocks.push_back({s, s});
    if (joint) blocks.push_back({kin.data(), kin.data()});
    if (cov.Compute(blocks, &problem)) {
      Eigen::Matrix<double, 3, 3, Eigen::RowMajor> tt, ww, tw;
      cov.GetCovarianceBlock(tf, tf, tt.data());
      cov.GetCovarianceBlock(wf, wf, ww.data());
      cov.GetCovarianceBlock(tf, wf, tw.data());
      // Residuals are in units of sigma_3d (3D) or px with unit weight: scale by the residual variance.
      double var = p.pixels ? out.sigma * out.sigma : std::pow(out.sigma / p.sigma_3d_mm, 2);
      if (robot || joint) {
        // Whitened residuals (pixels / pixel_sigma and the priors): the reduced chi-square of the whole fit.
        double cost = 0;
        problem.Evaluate(ceres::Problem::EvaluateOptions(), &cost, nullptr, nullptr, nullptr);
        var = 2 * cost / std::max(1, m - n_par);
      }
      out.cov.block<3, 3>(0, 0) = tt * var;
      out.cov.block<3, 3>(3, 3) = ww * var;
      out.cov.block<3, 3>(0, 3) = tw * var;
      out.cov.block<3, 3>(3, 0) = tw.transpose() * var;
      out.cov_hand_eye = out.cov;
      if (p.free_scale) {
        double v = 0;
        cov.GetCovarianceBlock(s, s, &v);
        out.scale_sd = std::sqrt(std::max(0.0, v * var));
      }
      if (joint) {
        Eigen::Matrix<double, 9, 9, Eigen::RowMajor> kk;
        cov.GetCovarianceBlock(kin.data(), kin.data(), kk.data());
        out.intrinsics_cov = kk * var;
      }
      // fTc's rows of a matrix over theta: [translation (tf); rotation (wf)].
      auto ftc_rows = [](const Eigen::MatrixXd& M) {
        Eigen::MatrixXd F(6, M.cols());
        F.topRows(3) = M.middleRows(3, 3), F.bottomRows(3) = M.topRows(3);
        return F;
      };
      bool propagate_lens = false;
      std::vector<double*> params = theta;
      if (with_k) params.push_back(kin.data());
      if (propagate) problem.SetParameterBlockVariable(kin.data());
      Eigen::MatrixXd J;
      std::vector<double> res;
      if (with_k && dense_jacobian(problem, fit_blocks, params, J, res)) {
        // J = [J_theta J_k] (the observations and the arm's priors, not the intrinsics' prior).
        const int kc = static_cast<int>(J.cols()) - (joint ? k_free : 9);
        const Eigen::MatrixXd Jt = J.leftCols(kc), Jk = J.rightCols(J.cols() - kc);
        const Eigen::LDLT<Eigen::MatrixXd> H(Jt.transpose() * Jt);
        if (H.info() != Eigen::Success) {
          out.message = "the intrinsics' share of fTc's covariance not computed (singular normal equations)";
        } else if (joint) {
          // Without the intrinsics' part: fTc's covariance were they known (conditional on them).
          const Eigen::MatrixXd Hinv = H.solve(Eigen::MatrixXd::Identity(kc, kc));
          const Eigen::MatrixXd F = ftc_rows(Hinv);
          out.cov_hand_eye = ftc_rows(F.transpose()).transpose() * var;
          if (p.intrinsics == IntrinsicsMode::pinhole && has_prior) propagate_lens = true;
        } else {
          // Held fixed: how fTc follows the intrinsics (d theta / d k = -(Jt'Jt)^-1 Jt'Jk, Gauss-Newton at the
          // solution), and the file's covariance through it.
          const Eigen::MatrixXd A = ftc_rows(-H.solve(Jt.transpose() * Jk));
          out.cov += A * p.intrinsics_cov->cov * A.transpose();
          out.propagated = true;
        }
      }
      if (propagate_lens && p.intrinsics_cov->cov.bottomRightCorner(5, 5).diagonal().maxCoeff() > 0) {
        // Pinhole: the lens held at the file's values, its covariance propagated as above, into fTc's and into
        // fx fy cx cy's (the prior's rows depend on the lens too: prior_square_root).
        problem.SetManifold(kin.data(), nullptr);
        std::vector<ceres::ResidualBlockId> blocks = fit_blocks;
        blocks.insert(blocks.end(), k_prior_blocks.begin(), k_prior_blocks.end());
        std::vector<double*> all = theta;
        all.push_back(kin.data());
        if (dense_jacobian(problem, blocks, all, J, res)) {
          const int nx = static_cast<int>(J.cols()) - 5;
          const Eigen::MatrixXd Jx = J.leftCols(nx), Jd = J.rightCols(5);
          const Eigen::LDLT<Eigen::MatrixXd> Hx(Jx.transpose() * Jx);
          if (Hx.info() == Eigen::Success) {
            const Eigen::MatrixXd A = -Hx.solve(Jx.transpose() * Jd);  // d [theta, k4] / d lens
            const Eigen::MatrixXd Sdd = p.intrinsics_cov->cov.bottomRightCorner(5, 5);
            const Eigen::MatrixXd Af = ftc_rows(A.topRows(nx - 4)), Ak = A.bottomRows(4);
            out.cov += Af * Sdd * Af.transpose();
            out.intrinsics_cov.topLeftCorner(4, 4) += Ak * Sdd * Ak.transpose();
            out.propagated = true;
          }
        }
      }
    } else {
      out.message = "covariance not computed (rank-deficient problem)";
    }
  }
  out.ok = true;
  return out;
}

}  // namespace humanpt::handeye::detail

#include <humanpt/pose/tob_pose.hpp>

#include <humanpt/config.hpp>

#include <ceres/ceres.h>
#include <ceres/rotation.h>

#include <cmath>

namespace humanpt {

PoseParams PoseParams::from_config(const Config& config) {
  PoseParams p;
  const ConfigNode s = config.section("pose");
  if (!s.defined()) return p;
  s.check_keys({"max_rms_px", "max_iterations", "disc_bias_correction"});
  p.disc_bias_correction = s.get<bool>("disc_bias_correction", p.disc_bias_correction);
  p.max_rms_px = s.get<double>("max_rms_px", p.max_rms_px);
  if (!(p.max_rms_px > 0)) s.child("max_rms_px").fail("expected > 0 px");
  p.max_iterations = s.get<int>("max_iterations", p.max_iterations);
  if (p.max_iterations < 1 || p.max_iterations > 1000) s.child("max_iterations").fail("expected [1, 1000]");
  return p;
}

namespace {

PoseResult not_complete(const Detection& d) {
  PoseResult r;
  r.pairs = d.pairs;
  r.error = d.error.empty() ? "fewer than three sources" : d.error;
  return r;
}

double rms_px(const PsvsModel& m, const std::vector<SourcePair>& measured, const std::array<Vec3, 3>& pts) {
  double s = 0;
  for (std::size_t i = 0; i < 3; ++i) {
    const double e = m.reprojection_error_px(pts[i], {measured[i].right_px, measured[i].left_px});
    s += e * e;
  }
  return std::sqrt(s / 12.0);  // per image coordinate
}

}  // namespace

Eq78Estimator::Eq78Estimator(const PsvsModel& model, const PoseParams& params) : model_(model), p_(params) {}
Eq78Estimator::Eq78Estimator(const Config& c)
    : Eq78Estimator(PsvsModel(PsvsParams::from_config(c.section("psvs"))), PoseParams::from_config(c)) {}

PoseResult Eq78Estimator::estimate(const Detection& d) {
  if (!d.complete()) return not_complete(d);
  PoseResult r;
  r.pairs = d.pairs;
  const auto frame = tob_frame_from_points(d.pairs[0].point_mm, d.pairs[1].point_mm, d.pairs[2].point_mm);
  if (!frame) {
    r.error = "sources are collinear";
    return r;
  }
  r.cTg = *frame;
  r.rms_reprojection_px = rms_px(model_, d.pairs, {d.pairs[0].point_mm, d.pairs[1].point_mm, d.pairs[2].point_mm});
  r.ok = r.rms_reprojection_px <= p_.max_rms_px;
  if (!r.ok) r.error = "reprojection error " + std::to_string(r.rms_reprojection_px) + " px above pose.max_rms_px";
  return r;
}

namespace {

// One source seen in one view: residual of the projection of the model point under the pose.
struct ViewResidual {
  ViewResidual(const Vec3& model_g, const Vec3& centre, const Mat3& axes, double au, double av, double u0, double v0,
               const Vec2* measured)
      : g(model_g), o(centre), At(axes.transpose()), au(au), av(av), u0(u0), v0(v0), uv(measured) {}
  template <class T>
  bool operator()(const T* aa, const T* t, T* res) const {
    const T pg[3] = {T(g.x()), T(g.y()), T(g.z())};
    T pc[3];
    ceres::AngleAxisRotatePoint(aa, pg, pc);
    const T d[3] = {pc[0] + t[0] - T(o.x()), pc[1] + t[1] - T(o.y()), pc[2] + t[2] - T(o.z())};
    // In the view camera's own axes (identity but for a misaligned left mirror, psvs.left_rotation_deg).
    T q[3];
    for (int i = 0; i < 3; ++i) q[i] = T(At(i, 0)) * d[0] + T(At(i, 1)) * d[1] + T(At(i, 2)) * d[2];
    res[0] = T(u0) + T(au) * q[0] / q[2] - T(uv->x());
    res[1] = T(v0) + T(av) * q[1] / q[2] - T(uv->y());
    return true;
  }
  Vec3 g, o;
  Mat3 At;
  double au, av, u0, v0;
  const Vec2* uv;  ///< this source's target in this view, set before each solve
};

}  // namespace

// Built once: six residual blocks over the pose (angle-axis, translation) that read their targets from
// `targets`; each fit sets the targets and the start, and solves again (no allocation per frame).
struct RigidFitEstimator::Problem {
  Problem(const PsvsModel& model, const std::array<Vec3, 3>& model_g) {
    const auto& mp = model.params();
    for (std::size_t i = 0; i < 3; ++i) {
      using Cost = ceres::AutoDiffCostFunction<ViewResidual, 2, 3, 3>;
      problem.AddResidualBlock(
          new Cost(new ViewResidual(model_g[i], model.right_centre(), Mat3::Identity(), mp.au, mp.av, mp.u0R, mp.v0R, &targets[i])),
          nullptr, aa, t);
      problem.AddResidualBlock(new Cost(new ViewResidual(model_g[i], model.left_centre(), model.left_axes(), model.au_left(),
                                                         model.av_left(), mp.u0L, mp.v0L, &targets[i + 3])),
                               nullptr, aa, t);
    }
  }
  std::array<Vec2, 6> targets;
  double aa[3] = {0, 0, 0}, t[3] = {0, 0, 0};
  ceres::Problem problem;
};

RigidFitEstimator::~RigidFitEstimator() = default;

RigidFitEstimator::RigidFitEstimator(const PsvsModel& model, const TobLayout& layout, const PoseParams& params)
    : model_(model), layout_(layout), model_g_(layout.sources_in_g()), p_(params) {}
RigidFitEstimator::RigidFitEstimator(const Config& c)
    : RigidFitEstimator(PsvsModel(PsvsParams::from_config(c.section("psvs"))),
                        TobLayout::from_config(c.section("tob")), PoseParams::from_config(c)) {}

PoseResult RigidFitEstimator::estimate(const Detection& d) {
  if (!d.complete()) return not_complete(d);
  PoseResult r;
  r.pairs = d.pairs;
  // Start: eq. 7-8 on the triangulated points; the layout frame then differs only by the noise.
  const auto start = tob_frame_from_points(d.pairs[0].point_mm, d.pairs[1].point_mm, d.pairs[2].point_mm);
  if (!start) {
    r.error = "sources are collinear";
    return r;
  }
  // Targets per source and view (right, left). A disc's blob centre is the centre of its image ellipse,
  // not the image of its centre: the difference (up to ~0.007 px, opposite in the two views, hence a
  // depth bias) is taken off the measurements. It changes slowly with the pose, so the eq. 7-8 start
  // (within ~0.1 deg and 0.1 mm of the answer) is close enough to compute it.
  std::array<Vec2, 6> targets;
  for (std::size_t i = 0; i < 3; ++i) {
    targets[i] = d.pairs[i].right_px, targets[i + 3] = d.pairs[i].left_px;
    if (!p_.disc_bias_correction) continue;
    const Vec3 c = *start * model_g_[i];
    const double radius = layout_.source_diameter_mm / 2;
    targets[i] -= disc_image_centre(model_, c, start->linear(), radius, true) - model_.project_right(c);
    targets[i + 3] -= disc_image_centre(model_, c, start->linear(), radius, false) - model_.project_left(c);
  }
  Pose cTg = *start;
  std::string failure;
  if (!fit(targets, cTg, failure)) {
    r.error = "rigid fit failed: " + failure;
    return r;
  }
  r.cTg = cTg;
  std::vector<SourcePair> corrected = d.pairs;
  std::array<Vec3, 3> fitted;
  for (std::size_t i = 0; i < 3; ++i) {
    fitted[i] = r.cTg * model_g_[i];
    r.pairs[i].point_mm = fitted[i];
    corrected[i].right_px = targets[i], corrected[i].left_px = targets[i + 3];
  }
  r.rms_reprojection_px = rms_px(model_, corrected, fitted);
  r.ok = r.rms_reprojection_px <= p_.max_rms_px;
  if (!r.ok) r.error = "reprojection error " + std::to_string(r.rms_reprojection_px) + " px above pose.max_rms_px";
  return r;
}

bool RigidFitEstimator::fit(const std::array<Vec2, 6>& targets, Pose& cTg, std::string& failure) {
  if (!problem_) problem_ = std::make_unique<Problem>(model_, model_g_);
  Problem& fp = *problem_;
  fp.targets = targets;
  const Eigen::AngleAxisd aa0(cTg.linear());
  double* aa = fp.aa;
  double* t = fp.t;
  for (int k = 0; k < 3; ++k) aa[k] = aa0.angle() * aa0.axis()[k], t[k] = cTg.translation()[k];
  ceres::Solver::Options so;
  so.linear_solver_type = ceres::DENSE_NORMAL_CHOLESKY;  // 12 x 6: the normal equations are well conditioned
  so.max_num_iterations = p_.max_iterations;
  so.function_tolerance = 1e-12;
  so.parameter_tolerance = 1e-12;
  so.gradient_tolerance = 1e-14;
  so.logging_type = ceres::SILENT;
  so.num_threads = 1;
  ceres::Solver::Summary summary;
  ceres::Solve(so, &fp.problem, &summary);
  if (!summary.IsSolutionUsable()) {
    failure = summary.message;
    return false;
  }
  const Vec3 axis(aa[0], aa[1], aa[2]);
  cTg = Pose::Identity();
  cTg.linear() = rotation_from_vector(axis);
  cTg.translation() = Vec3(t[0], t[1], t[2]);
  return true;
}

Vec2 disc_image_centre(const PsvsModel& model, const Vec3& centre_c, const Mat3& cRg, double radius_mm, bool right) {
  // The disc plane maps to the image by H = K [e1 e2 c - O]; the circle s^2 + t^2 = r^2 maps to the
  // conic H^-T diag(1, 1, -r^2) H^-1, whose centre solves its upper 2x2 block against its last column.
  const auto& p = model.params();
  const Vec3 o = right ? model.right_centre() : model.left_centre();
  Mat3 K = Mat3::Identity();
  K(0, 0) = right ? p.au : model.au_left();
  K(1, 1) = right ? p.av : model.av_left();
  K(0, 2) = right ? p.u0R : p.u0L;
  K(1, 2) = right ? p.v0R : p.v0L;
  Mat3 M;
  const Mat3 At = right ? Mat3::Identity() : Mat3(model.left_axes().transpose());  // the view's own axes
  M.col(0) = At * cRg.col(0);
  M.col(1) = At * cRg.col(1);
  M.col(2) = At * (centre_c - o);
  const Mat3 Hinv = (K * M).inverse();
  const Mat3 Ci = Hinv.transpose() * Eigen::Vector3d(1, 1, -radius_mm * radius_mm).asDiagonal() * Hinv;
  return Ci.topLeftCorner<2, 2>().ldlt().solve(-Ci.topRightCorner<2, 1>());
}

}  // namespace humanpt

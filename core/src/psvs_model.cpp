#include <humanpt/psvs/psvs_model.hpp>

#include <humanpt/config.hpp>

#include <opencv2/calib3d.hpp>

#include <cmath>
#include <stdexcept>
#include <string>

namespace humanpt {

PsvsParams PsvsParams::from_config(const ConfigNode& s) {
  PsvsParams p;
  if (!s.defined()) s.fail("missing required section (expected the PSVS camera model: au, av, u0R, ...)");
  // psvs.from: FILE, the psvs section of a calibrate-psvs (or calibrate-cell) output.
  if (const std::optional<Config> file = load_section_from(s)) return from_config(file->section("psvs"));
  s.check_keys({"image_width", "image_height", "au", "av", "u0R", "v0R", "u0L", "v0L", "b", "mirror_thickness",
                "refraction_index", "omega1_deg", "au_left", "av_left", "distortion", "u0", "v0", "left_rotation_deg"});
  p.image_width = s.require<int>("image_width");
  p.image_height = s.require<int>("image_height");
  p.au = s.require<double>("au");
  p.av = s.require<double>("av");
  p.u0R = s.require<double>("u0R");
  p.v0R = s.require<double>("v0R");
  p.u0L = s.require<double>("u0L");
  p.v0L = s.require<double>("v0L");
  p.b_mm = s.require<double>("b");
  p.mirror_thickness_mm = s.get<double>("mirror_thickness", p.mirror_thickness_mm);
  p.refraction_index = s.get<double>("refraction_index", p.refraction_index);
  p.omega1_deg = s.get<double>("omega1_deg", p.omega1_deg);
  if (s.has("au_left")) p.au_left = s.require<double>("au_left");
  if (s.has("av_left")) p.av_left = s.require<double>("av_left");
  if (s.has("distortion")) p.distortion = s.require<std::vector<double>>("distortion");
  if (s.has("u0")) p.u0 = s.require<double>("u0");
  if (s.has("v0")) p.v0 = s.require<double>("v0");
  if (s.has("left_rotation_deg")) p.left_rotation_deg = s.require<Vec3>("left_rotation_deg");
  try {
    p.validate();
  } catch (const std::invalid_argument& e) {
    s.fail(e.what());
  }
  return p;
}

void PsvsParams::validate() const {
  auto need = [](bool ok, const std::string& what) {
    if (!ok) throw std::invalid_argument(what);
  };
  need(image_width >= 16 && image_width <= 16384, "image_width must be in [16, 16384] px");
  need(image_height >= 16 && image_height <= 16384, "image_height must be in [16, 16384] px");
  need(au > 0 && av > 0, "au and av must be > 0 px");
  need(!au_left || *au_left > 0, "au_left must be > 0 px");
  need(!av_left || *av_left > 0, "av_left must be > 0 px");
  need(b_mm > 0, "b (baseline) must be > 0 mm");
  need(mirror_thickness_mm >= 0, "mirror_thickness must be >= 0 mm");
  need(refraction_index >= 1.0, "refraction_index must be >= 1");
  need(omega1_deg > 0 && omega1_deg < 90, "omega1_deg must be in (0, 90) deg");
  need(distortion.empty() || distortion.size() == 4 || distortion.size() == 5,
       "distortion must list 4 or 5 coefficients (k1 k2 p1 p2 [k3])");
  // Beyond a few degrees the mirrors are not misaligned but broken, and the eq. 4 start of the ML
  // triangulation (on rectified pixels) would no longer be the parallel model's.
  need(!left_rotation_deg || (left_rotation_deg->allFinite() && left_rotation_deg->norm() <= kMaxLeftRotationDeg),
       "left_rotation_deg must be 3 finite angles (deg, a rotation vector) of at most 5 deg in all");
}

RefractionShift refraction_shift(double d_mm, double n, double omega1_deg) {
  const double omega1 = deg2rad(omega1_deg);
  const double theta_i = kPi / 2 - omega1;
  const double theta_r = std::asin(std::sin(theta_i) / n);
  RefractionShift s;
  s.m_mm = d_mm * std::cos(omega1 + theta_r) / std::cos(theta_r);                       // eq. 5
  s.l_mm = d_mm / std::cos(theta_r) *
           (1 - std::sin(omega1 + theta_r) + std::cos(omega1 + theta_r) * std::tan(omega1));  // eq. 6
  return s;
}

PsvsModel::PsvsModel(const PsvsParams& params)
    : p_(params),
      shift_(refraction_shift(params.mirror_thickness_mm, params.refraction_index, params.omega1_deg)),
      auL_(params.au_left.value_or(params.au)),
      avL_(params.av_left.value_or(params.av)),
      u0_(params.u0.value_or(0.5 * (params.u0R + params.u0L))),
      v0_(params.v0.value_or(0.5 * (params.v0R + params.v0L))) {
  p_.validate();
  if (p_.left_rotation_deg) {
    const Vec3 r = *p_.left_rotation_deg;
    if (r.norm() > 0) left_axes_ = Eigen::AngleAxisd(deg2rad(r.norm()), r.normalized()).toRotationMatrix();
    Mat3 K;
    K << auL_, 0, p_.u0L, 0, avL_, p_.v0L, 0, 0, 1;
    // A left pixel's ray in the left camera, turned into C and seen by the parallel camera: K R K^-1.
    rectify_ = K * left_axes_ * K.inverse();
    unrectify_ = rectify_.inverse();
  }
}

namespace {
Vec2 apply_homography(const Mat3& H, const Vec2& px) {
  const Vec3 q = H * Vec3(px.x(), px.y(), 1.0);
  return Vec2(q.x() / q.z(), q.y() / q.z());
}
}  // namespace

Vec2 PsvsModel::rectify_left(const Vec2& px) const { return left_rotated() ? apply_homography(rectify_, px) : px; }
Vec2 PsvsModel::unrectify_left(const Vec2& px) const {
  return left_rotated() ? apply_homography(unrectify_, px) : px;
}

Vec3 PsvsModel::right_centre() const { return Vec3(p_.b_mm / 2, 0, -p_.b_mm / 2); }
Vec3 PsvsModel::left_centre() const {
  return Vec3(-p_.b_mm / 2 - shift_.m_mm, 0, -p_.b_mm / 2 + shift_.l_mm);
}

Vec2 PsvsModel::project_right(const Vec3& p) const {
  const Vec3 o = right_centre();
  const double zr = p.z() - o.z();
  return Vec2(p_.u0R + p_.au * (p.x() - o.x()) / zr, p_.v0R + p_.av * (p.y() - o.y()) / zr);
}

Vec2 PsvsModel::project_left(const Vec3& p) const {
  const Vec3 q = left_axes_.transpose() * (p - left_centre());  // in the left camera's own axes
  return Vec2(p_.u0L + auL_ * q.x() / q.z(), p_.v0L + avL_ * q.y() / q.z());
}

std::optional<StereoPoint> PsvsModel::project(const Vec3& p) const {
  if (p.z() - right_centre().z() <= 1e-6 || (left_axes_.transpose() * (p - left_centre())).z() <= 1e-6)
    return std::nullopt;
  return StereoPoint{project_right(p), project_left(p)};
}

std::optional<Vec3> PsvsModel::triangulate_eq4(const StereoPoint& measured) const {
  // General form (eq. 2); with equal intrinsics it is exactly eq. 4. A rotated left camera: on the
  // rectified left pixel, where the parallel camera of the equations would see the same ray.
  const StereoPoint s{measured.right, rectify_left(measured.left)};
  const Vec3 oR = right_centre(), oL = left_centre();
  const double dR = s.right.x() - p_.u0R, dL = s.left.x() - p_.u0L;
  const double den = auL_ * dR - p_.au * dL;
  // Visible points have the larger u - u0 in the left view (positive disparity).
  if (!(dL / auL_ - dR / p_.au > 1e-12)) return std::nullopt;
  const double z = (auL_ * dR * oR.z() - p_.au * dL * oL.z() + auL_ * p_.au * (oL.x() - oR.x())) / den;
  const double x = dR / p_.au * (z - oR.z()) + oR.x();
  const double y = (s.right.y() - p_.v0R) / p_.av * (z - oR.z()) + oR.y();
  return Vec3(x, y, z);
}

std::optional<Vec3> PsvsModel::triangulate_ml(const StereoPoint& measured) const {
  const auto start = triangulate_eq4(measured);
  if (!start) return std::nullopt;
  // Gauss-Newton on the four image residuals; the start is within a fraction of a pixel, so a few
  // iterations reach the minimum. The y of eq. 4 uses the right view only; this uses both. With a
  // rotated left camera the residuals are taken on the rectified left pixel: the homography of a turn of a
  // few degrees scales image distances by 1 +- 1e-3, so the minimum is the same to well below the noise.
  const StereoPoint s{measured.right, rectify_left(measured.left)};
  Vec3 p = *start;
  const Vec3 oL = left_centre();
  for (int it = 0; it < 6; ++it) {
    Eigen::Matrix<double, 4, 3> J;
    Eigen::Vector4d r;
    if (!projection_jacobian(p, J)) return start;
    const double zl = p.z() - oL.z();
    const Vec2 pr = project_right(p);
    const Vec2 pl(p_.u0L + auL_ * (p.x() - oL.x()) / zl, p_.v0L + avL_ * (p.y() - oL.y()) / zl);  // parallel
    r << pr.x() - s.right.x(), pr.y() - s.right.y(), pl.x() - s.left.x(), pl.y() - s.left.y();
    // 3x3 normal equations: Eigen inverts a fixed 3x3 by cofactors, cheaper than a factorisation.
    const Eigen::Matrix3d N = J.transpose() * J;
    Eigen::Matrix3d N_inv;
    bool invertible = false;
    N.computeInverseWithCheck(N_inv, invertible);
    if (!invertible) break;
    const Vec3 step = N_inv * (-J.transpose() * r);
    p += step;
    if (step.norm() < 1e-5) break;  // quadratic convergence: what remains is ~1e-10 mm
  }
  return p;
}

bool PsvsModel::projection_jacobian(const Vec3& p, Eigen::Matrix<double, 4, 3>& J) const {
  const Vec3 oR = right_centre(), oL = left_centre();
  const double zr = p.z() - oR.z(), zl = p.z() - oL.z();
  if (zr <= 0 || zl <= 0) return false;
  J << p_.au / zr, 0, -p_.au * (p.x() - oR.x()) / (zr * zr),  //
      0, p_.av / zr, -p_.av * (p.y() - oR.y()) / (zr * zr),   //
      auL_ / zl, 0, -auL_ * (p.x() - oL.x()) / (zl * zl),     //
      0, avL_ / zl, -avL_ * (p.y() - oL.y()) / (zl * zl);
  return true;
}

std::optional<Mat3> PsvsModel::triangulation_covariance(const Vec3& p_c, double sigma_px) const {
  Eigen::Matrix<double, 4, 3> J;
  if (!projection_jacobian(p_c, J)) return std::nullopt;
  Mat3 N_inv;
  bool invertible = false;
  (J.transpose() * J).computeInverseWithCheck(N_inv, invertible);
  if (!invertible) return std::nullopt;
  return Mat3(sigma_px * sigma_px * N_inv);
}

double PsvsModel::reprojection_error_px(const Vec3& p, const StereoPoint& s) const {
  const auto q = project(p);
  if (!q) return std::numeric_limits<double>::infinity();
  return std::sqrt((q->right - s.right).squaredNorm() + (q->left - s.left).squaredNorm());
}

double PsvsModel::disparity_at_depth_px(double z_mm) const {
  const auto q = project(Vec3(0, 0, z_mm));
  return q ? (rectify_left(q->left).x() - p_.u0L) - (q->right.x() - p_.u0R) : 0.0;
}

Vec2 PsvsModel::distort(const Vec2& ideal) const {
  if (!has_distortion()) return ideal;
  const auto& k = p_.distortion;
  const double x = (ideal.x() - u0_) / p_.au, y = (ideal.y() - v0_) / p_.av;
  const double r2 = x * x + y * y;
  const double k3 = k.size() > 4 ? k[4] : 0.0;
  const double radial = 1 + k[0] * r2 + k[1] * r2 * r2 + k3 * r2 * r2 * r2;
  const double xd = x * radial + 2 * k[2] * x * y + k[3] * (r2 + 2 * x * x);
  const double yd = y * radial + k[2] * (r2 + 2 * y * y) + 2 * k[3] * x * y;
  return Vec2(u0_ + p_.au * xd, v0_ + p_.av * yd);
}

Vec2 PsvsModel::undistort(const Vec2& measured) const {
  if (!has_distortion()) return measured;
  const cv::Matx33d K(p_.au, 0, u0_, 0, p_.av, v0_, 0, 0, 1);
  std::vector<cv::Point2d> in{{measured.x(), measured.y()}}, out;
  cv::undistortPoints(in, out, K, p_.distortion, cv::noArray(), K,
                      cv::TermCriteria(cv::TermCriteria::COUNT | cv::TermCriteria::EPS, 50, 1e-10));
  return Vec2(out[0].x, out[0].y);
}

}  // namespace humanpt
